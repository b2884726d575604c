#pragma once
// Whole-file reads for the binary parsers, refusing files above a size limit before allocating.
#include <cstdint>
#include <string>
#include <vector>

namespace mite::nn {

// Throws sim::BadInputFile (a std::runtime_error) naming the file when it is missing, a
// directory, unreadable, or larger than max_bytes (bounded while reading, whatever its kind).
std::vector<std::uint8_t> read_binary_file(const std::string& path, std::uint64_t max_bytes);

}  // namespace mite::nn
