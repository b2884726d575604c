#pragma once
// The header of an image file, checked before anything is decoded: a PNG whose header claims
// 30000 x 30000 pixels is 855 KB on disk and 1.8 GB once decoded, so its size, bit depth and
// channels are read from the IHDR chunk and bounded first. Only PNG is accepted as input
// (textures, card images, KITTI frames): its header is fixed-size and easy to check.
#include <cstdint>
#include <span>
#include <string>

namespace mite::render {

struct ImageHeader {
  int width = 0;
  int height = 0;
  int bit_depth = 0;  // bits per sample: 1, 2, 4, 8 or 16
  int channels = 0;   // after decoding: 1 grey, 2 grey + alpha, 3 RGB (also palette), 4 RGBA
};

// Bounds on an input image, checked on its header (docs/RELIABILITY.md, "Limits").
struct ImageLimits {
  int max_side = 8192;                        // pixels, either side
  std::uint64_t max_pixels = 1ull << 24;      // width x height (16 Mi: at most 128 MiB decoded)
  std::uint64_t max_file_bytes = 64ull << 20;  // the file itself
};

// Reads and checks the PNG signature and IHDR chunk of `bytes`. Throws sim::BadInputFile naming
// `source` (escaped) for anything else: not a PNG, a truncated or malformed header, a size,
// depth or colour type out of bounds. Never quotes the bytes.
ImageHeader check_image_header(std::span<const std::uint8_t> bytes, const std::string& source,
                               const ImageLimits& limits = {});

}  // namespace mite::render
