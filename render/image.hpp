#pragma once
// 8-bit images as plain data, their 64-bit hash for the trace, and PNG input/output.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mite::render {

// Row-major, top row first, channels interleaved (1 = grey, 3 = RGB).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;

  std::uint8_t& at(int x, int y, int channel = 0) {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + channel];
  }
  std::uint8_t at(int x, int y, int channel = 0) const {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + channel];
  }
};

// An image of the given size filled with `value`.
Image make_image(int width, int height, int channels, std::uint8_t value = 0);

// 64-bit FNV-1a over width, height and channels (each as 4 little-endian bytes), then the pixel
// bytes. The header makes a 64x32 image differ from a 32x64 one with the same bytes.
std::uint64_t frame_hash(const Image& image);

// Writes a grey or RGB PNG whole, replacing what is at `file` and never writing through a link
// (render/image_codecs.hpp); throws std::runtime_error naming the file if it cannot be written.
void write_png(const std::filesystem::path& file, const Image& image);

// Reads a PNG as 8-bit grey (channels = 1) or RGB (channels = 3): the file is read bounded
// (ImageLimits::max_file_bytes) and its header checked (render/image_header.hpp) before it is
// decoded. Throws sim::BadInputFile naming the file if it is missing, not a PNG, over the
// limits or cannot be decoded.
Image read_image(const std::filesystem::path& file, int channels = 1);
// The same from bytes already read; `source` names them in messages.
Image decode_image(const std::vector<std::uint8_t>& bytes, const std::string& source, int channels = 1);

}  // namespace mite::render
