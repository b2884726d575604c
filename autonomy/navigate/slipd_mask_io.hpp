#pragma once
// Leaky-SLIPD mask files. A small text format, one mask per file:
//
//   mite-slipd-mask 1          <- magic and format version
//   patch_size 7               <- n, odd
//   leak 0.01                  <- leaky-ReLU slope
//   w00 w01 ... w06            <- n lines of n weights, row-major, '#' starts a comment line
//   ...
//
// Numbers are written with 17 significant digits so that a save/load round trip is exact.
#include <cstdint>
#include <filesystem>
#include <string>

#include "autonomy/navigate/slipd.hpp"

namespace mite::navigate {

void save_slipd_mask(const std::filesystem::path& path, const SlipdMask& mask);

// The largest mask file read: a 31 x 31 mask of 17-digit weights is about 25 KB.
inline constexpr std::uint64_t kMaxSlipdMaskBytes = 1u << 20;

// Throws sim::BadInputFile (a std::runtime_error) naming the file (and line) when it is missing,
// over kMaxSlipdMaskBytes, malformed, has the wrong number of weights, or — when
// expected_patch_size > 0 — a different patch size. Messages never quote the file's text.
SlipdMask load_slipd_mask(const std::filesystem::path& path, int expected_patch_size = 0);
// The same from the file's text, already read; `source` names it in messages.
SlipdMask parse_slipd_mask(const std::string& text, const std::filesystem::path& source, int expected_patch_size = 0);

}  // namespace mite::navigate
