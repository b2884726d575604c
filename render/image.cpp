#include "render/image.hpp"

#include "render/image_codecs.hpp"

#include <opencv2/imgcodecs.hpp>  // the cv::IMREAD_* flags only
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "render/image_header.hpp"
#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"

namespace mite::render {

namespace {
constexpr std::uint64_t kFnvOffset = 0xCBF29CE484222325ull;
constexpr std::uint64_t kFnvPrime = 0x100000001B3ull;

void hash_u32(std::uint64_t& h, std::uint32_t value) {
  for (int byte = 0; byte < 4; ++byte) {
    h ^= (value >> (8 * byte)) & 0xFFu;
    h *= kFnvPrime;
  }
}

void check_channels(int channels, const std::filesystem::path& file) {
  if (channels != 1 && channels != 3)
    throw std::invalid_argument("image file '" + sim::printable(file.string()) + "': channels must be 1 or 3, got " +
                             std::to_string(channels));
}
}  // namespace

Image make_image(int width, int height, int channels, std::uint8_t value) {
  Image image{width, height, channels, {}};
  image.pixels.assign(static_cast<std::size_t>(width) * height * channels, value);
  return image;
}

std::uint64_t frame_hash(const Image& image) {
  std::uint64_t h = kFnvOffset;
  hash_u32(h, static_cast<std::uint32_t>(image.width));
  hash_u32(h, static_cast<std::uint32_t>(image.height));
  hash_u32(h, static_cast<std::uint32_t>(image.channels));
  for (std::uint8_t byte : image.pixels) {
    h ^= byte;
    h *= kFnvPrime;
  }
  return h;
}

void write_png(const std::filesystem::path& file, const Image& image) {
  check_channels(image.channels, file);
  const std::size_t expected = static_cast<std::size_t>(image.width) * image.height * image.channels;
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != expected)
    throw std::runtime_error("image file '" + file.string() + "': image is empty or inconsistent");
  const int type = image.channels == 1 ? CV_8UC1 : CV_8UC3;
  // OpenCV wraps our buffer without copying; it only reads it.
  const cv::Mat view(image.height, image.width, type, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat to_write;  // a separate Mat: converting into one that shares `view` would edit `image`
  if (image.channels == 3)
    cv::cvtColor(view, to_write, cv::COLOR_RGB2BGR);
  else
    to_write = view;
  write_png_file(file.string(), to_write);
}

Image read_image(const std::filesystem::path& file, int channels) {
  check_channels(channels, file);
  std::vector<std::uint8_t> bytes;
  try {  // bounded while reading, whatever the file is (a FIFO, /dev/zero)
    bytes = sim::read_bytes_bounded(file, ImageLimits{}.max_file_bytes);
  } catch (const sim::BadInputFile& e) {
    throw sim::BadInputFile(std::string("image file ") + e.what());
  }
  return decode_image(bytes, file.string(), channels);
}

Image decode_image(const std::vector<std::uint8_t>& bytes, const std::string& source, int channels) {
  check_channels(channels, source);
  // The header first: size, depth and channels are bounded before anything is decoded.
  const ImageHeader header = check_image_header(bytes, source);
  const std::string file = sim::printable(source);
  cv::Mat decoded;
  try {
    decoded = imdecode_bytes(bytes, channels == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    throw sim::BadInputFile("image file '" + file + "': the PNG cannot be decoded");
  }
  if (decoded.empty()) throw sim::BadInputFile("image file '" + file + "': the PNG cannot be decoded");
  if (decoded.cols != header.width || decoded.rows != header.height)
    throw sim::BadInputFile("image file '" + file + "': decoded to a size its header does not give");
  if (channels == 3) cv::cvtColor(decoded, decoded, cv::COLOR_BGR2RGB);
  Image image{decoded.cols, decoded.rows, channels, {}};
  image.pixels.resize(static_cast<std::size_t>(decoded.cols) * decoded.rows * channels);
  const std::size_t row_bytes = static_cast<std::size_t>(decoded.cols) * channels;
  for (int y = 0; y < decoded.rows; ++y) {
    const std::uint8_t* row = decoded.ptr<std::uint8_t>(y);
    std::copy(row, row + row_bytes, image.pixels.begin() + static_cast<std::ptrdiff_t>(y * row_bytes));
  }
  return image;
}

}  // namespace mite::render
