#include "autonomy/nn/file_io.hpp"

#include "sim/bounded_file.hpp"

namespace mite::nn {

std::vector<std::uint8_t> read_binary_file(const std::string& path, std::uint64_t max_bytes) {
  return sim::read_bytes_bounded(path, max_bytes);
}

}  // namespace mite::nn
