#include "render/image_header.hpp"

#include <algorithm>

#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"

namespace mite::render {
namespace {

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

[[noreturn]] void refuse(const std::string& source, const std::string& problem) {
  throw sim::BadInputFile("image file '" + sim::printable(source) + "': " + problem);
}

std::uint32_t big_endian_u32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// Channels after decoding for a PNG colour type, 0 if the type or its depth is not valid.
int channels_of(int colour_type, int depth) {
  switch (colour_type) {
    case 0: return depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16 ? 1 : 0;  // grey
    case 2: return depth == 8 || depth == 16 ? 3 : 0;                                           // RGB
    case 3: return depth == 1 || depth == 2 || depth == 4 || depth == 8 ? 3 : 0;                // palette
    case 4: return depth == 8 || depth == 16 ? 2 : 0;                                           // grey + alpha
    case 6: return depth == 8 || depth == 16 ? 4 : 0;                                           // RGBA
    default: return 0;
  }
}

}  // namespace

ImageHeader check_image_header(std::span<const std::uint8_t> bytes, const std::string& source, const ImageLimits& limits) {
  if (bytes.size() > limits.max_file_bytes)
    refuse(source, "file of " + std::to_string(bytes.size()) + " bytes exceeds the limit of " + sim::describe_bytes(limits.max_file_bytes));
  // Signature (8), IHDR length (4) and type (4), then 13 bytes of IHDR data and its CRC (4).
  if (bytes.size() < 8 || !std::equal(kPngSignature, kPngSignature + 8, bytes.begin()))
    refuse(source, "not a PNG file (only PNG images are read)");
  if (bytes.size() < 8 + 8 + 13 + 4) refuse(source, "truncated PNG header (" + std::to_string(bytes.size()) + " bytes)");
  const std::uint8_t* ihdr = bytes.data() + 8;
  if (big_endian_u32(ihdr) != 13 || ihdr[4] != 'I' || ihdr[5] != 'H' || ihdr[6] != 'D' || ihdr[7] != 'R')
    refuse(source, "malformed PNG: the first chunk is not a 13-byte IHDR");
  const std::uint8_t* data = ihdr + 8;
  const std::uint32_t width = big_endian_u32(data), height = big_endian_u32(data + 4);
  const int depth = data[8], colour_type = data[9];
  if (width == 0 || height == 0) refuse(source, "PNG header gives an empty image");
  if (width > static_cast<std::uint32_t>(limits.max_side) || height > static_cast<std::uint32_t>(limits.max_side) ||
      std::uint64_t{width} * height > limits.max_pixels) {
    refuse(source, "PNG of " + std::to_string(width) + " x " + std::to_string(height) +
                       " pixels exceeds the limit of " + std::to_string(limits.max_side) + " pixels a side and " +
                       std::to_string(limits.max_pixels) + " pixels in all");
  }
  const int channels = channels_of(colour_type, depth);
  if (channels == 0)
    refuse(source, "PNG header has colour type " + std::to_string(colour_type) + " with bit depth " + std::to_string(depth) +
                       ", which PNG does not allow");
  if (data[10] != 0 || data[11] != 0 || data[12] > 1)
    refuse(source, "PNG header has an unknown compression, filter or interlace method");
  return {static_cast<int>(width), static_cast<int>(height), depth, channels};
}

}  // namespace mite::render
