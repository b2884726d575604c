// Fuzz target: image file headers (render::check_image_header), then the decode behind them
// (render::decode_image). Properties: a refused header throws sim::BadInputFile naming its
// source; an accepted one is within the limits, with a PNG channel count; a decode either
// refuses the same way or gives an image of exactly the header's size (so the header check
// bounds what the decoder allocates).
#include <cstdint>
#include <string>
#include <vector>

#include "render/image.hpp"
#include "render/image_header.hpp"
#include "sim/bounded_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using mite::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  // Small limits, so the bounds themselves are exercised at fuzzing sizes.
  const mite::render::ImageLimits limits{.max_side = 512, .max_pixels = 1u << 16, .max_file_bytes = 1u << 20};
  mite::render::ImageHeader header;
  try {
    header = mite::render::check_image_header(bytes, "fuzz.png", limits);
  } catch (const mite::sim::BadInputFile& e) {
    require(std::string(e.what()).find("fuzz.png") != std::string::npos, "a refused header names the source");
    return 0;
  }
  require(header.width >= 1 && header.width <= limits.max_side && header.height >= 1 && header.height <= limits.max_side,
          "an accepted header is within the side limit");
  require(static_cast<std::uint64_t>(header.width) * static_cast<std::uint64_t>(header.height) <= limits.max_pixels,
          "an accepted header is within the pixel limit");
  require(header.channels >= 1 && header.channels <= 4, "an accepted header has 1 to 4 channels");
  try {
    const mite::render::Image image = mite::render::decode_image(bytes, "fuzz.png", 1);
    require(image.width == header.width && image.height == header.height, "a decoded image has its header's size");
    require(image.pixels.size() == static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height),
            "a decoded grey image has one byte a pixel");
  } catch (const mite::sim::BadInputFile& e) {
    require(std::string(e.what()).find("fuzz.png") != std::string::npos, "a refused decode names the source");
  }
  return 0;
}
