#include "render/textures.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace mite::render {

namespace {

void check_size(sim::Problems& problems, int width, int height) {
  sim::require_int_in(problems, "width", width, 1, 8192);
  sim::require_int_in(problems, "height", height, 1, 8192);
}

void check_period(sim::Problems& problems, const char* field, int period, int width, int height) {
  sim::require_int_in(problems, field, period, 1, 8192);
  if (period >= 1 && (width % period != 0 || height % period != 0))
    problems.push_back(std::string(field) + ": expected a divisor of width and height, got " +
                       std::to_string(period));
}

void check_grey_pair(sim::Problems& problems, const char* low_name, int low, const char* high_name,
                     int high) {
  sim::require_int_in(problems, low_name, low, 0, 255);
  sim::require_int_in(problems, high_name, high, 0, 255);
  if (low > high)
    problems.push_back(std::string(high_name) + ": expected >= " + low_name + " (" +
                       std::to_string(low) + "), got " + std::to_string(high));
}

std::uint8_t to_grey(double value) {
  const double rounded = std::floor(value + 0.5);
  return static_cast<std::uint8_t>(rounded < 0.0 ? 0.0 : rounded > 255.0 ? 255.0 : rounded);
}

double smoothstep(double t) { return t * t * (3.0 - 2.0 * t); }

}  // namespace

sim::Problems ValueNoiseParams::validate() const {
  sim::Problems problems;
  check_size(problems, width, height);
  check_period(problems, "cell_px", cell_px, width, height);
  sim::require_int_in(problems, "octaves", octaves, 1, 16);
  sim::require_in(problems, "persistence", persistence, 0.0, 1.0);
  check_grey_pair(problems, "low", low, "high", high);
  return problems;
}

Image value_noise(const ValueNoiseParams& params, sim::RandomStream& stream) {
  sim::throw_if_any(params.validate(), "value_noise");
  std::vector<double> sum(static_cast<std::size_t>(params.width) * params.height, 0.0);
  double amplitude = 1.0;
  double total_amplitude = 0.0;
  int cell = params.cell_px;
  for (int octave = 0; octave < params.octaves && cell >= 1; ++octave) {
    // The lattice wraps around, so the texture tiles without a seam.
    const int cells_x = params.width / cell;
    const int cells_y = params.height / cell;
    std::vector<double> lattice(static_cast<std::size_t>(cells_x) * cells_y);
    for (double& value : lattice) value = stream.uniform01();
    for (int y = 0; y < params.height; ++y) {
      const int gy = y / cell;
      const double ty = smoothstep(static_cast<double>(y % cell) / cell);
      for (int x = 0; x < params.width; ++x) {
        const int gx = x / cell;
        const double tx = smoothstep(static_cast<double>(x % cell) / cell);
        const auto node = [&](int i, int j) {
          return lattice[static_cast<std::size_t>(j % cells_y) * cells_x + (i % cells_x)];
        };
        const double top = node(gx, gy) + (node(gx + 1, gy) - node(gx, gy)) * tx;
        const double bottom = node(gx, gy + 1) + (node(gx + 1, gy + 1) - node(gx, gy + 1)) * tx;
        sum[static_cast<std::size_t>(y) * params.width + x] += amplitude * (top + (bottom - top) * ty);
      }
    }
    total_amplitude += amplitude;
    amplitude *= params.persistence;
    if (cell % 2 != 0) break;  // a finer lattice must still divide the size to tile
    cell /= 2;
  }
  Image image = make_image(params.width, params.height, 1);
  for (std::size_t i = 0; i < sum.size(); ++i)
    image.pixels[i] = to_grey(params.low + (params.high - params.low) * sum[i] / total_amplitude);
  return image;
}

sim::Problems RandomTilesParams::validate() const {
  sim::Problems problems;
  check_size(problems, width, height);
  check_period(problems, "tile_px", tile_px, width, height);
  check_grey_pair(problems, "low", low, "high", high);
  return problems;
}

Image random_tiles(const RandomTilesParams& params, sim::RandomStream& stream) {
  sim::throw_if_any(params.validate(), "random_tiles");
  const int tiles_x = params.width / params.tile_px;
  const int tiles_y = params.height / params.tile_px;
  std::vector<std::uint8_t> levels(static_cast<std::size_t>(tiles_x) * tiles_y);
  for (auto& level : levels) level = static_cast<std::uint8_t>(stream.uniform_int(params.low, params.high));
  Image image = make_image(params.width, params.height, 1);
  for (int y = 0; y < params.height; ++y)
    for (int x = 0; x < params.width; ++x)
      image.at(x, y) = levels[static_cast<std::size_t>(y / params.tile_px) * tiles_x + x / params.tile_px];
  return image;
}

sim::Problems CheckerParams::validate() const {
  sim::Problems problems;
  check_size(problems, width, height);
  sim::require_int_in(problems, "square_px", square_px, 1, 8192);
  if (square_px >= 1 && (width % (2 * square_px) != 0 || height % (2 * square_px) != 0))
    problems.push_back("square_px: expected width and height to be multiples of 2 x square_px, got " +
                       std::to_string(square_px));
  sim::require_int_in(problems, "dark", dark, 0, 255);
  sim::require_int_in(problems, "light", light, 0, 255);
  return problems;
}

Image checker(const CheckerParams& params) {
  sim::throw_if_any(params.validate(), "checker");
  Image image = make_image(params.width, params.height, 1);
  for (int y = 0; y < params.height; ++y)
    for (int x = 0; x < params.width; ++x)
      image.at(x, y) = static_cast<std::uint8_t>(
          ((x / params.square_px + y / params.square_px) % 2 == 0) ? params.light : params.dark);
  return image;
}

sim::Problems StripesParams::validate() const {
  sim::Problems problems;
  check_size(problems, width, height);
  sim::require_int_in(problems, "period_px", period_px, 2, 8192);
  const int along = vertical ? width : height;
  if (period_px >= 2 && along % period_px != 0)
    problems.push_back(std::string("period_px: expected a divisor of ") +
                       (vertical ? "width" : "height") + ", got " + std::to_string(period_px));
  sim::require_in(problems, "duty", duty, 0.0, 1.0);
  sim::require_int_in(problems, "dark", dark, 0, 255);
  sim::require_int_in(problems, "light", light, 0, 255);
  return problems;
}

Image stripes(const StripesParams& params) {
  sim::throw_if_any(params.validate(), "stripes");
  const int light_px = static_cast<int>(std::floor(params.duty * params.period_px + 0.5));
  Image image = make_image(params.width, params.height, 1);
  for (int y = 0; y < params.height; ++y)
    for (int x = 0; x < params.width; ++x) {
      const int phase = (params.vertical ? x : y) % params.period_px;
      image.at(x, y) = static_cast<std::uint8_t>(phase < light_px ? params.light : params.dark);
    }
  return image;
}

Image blend(const Image& a, const Image& b, double weight_of_b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::invalid_argument("blend: images differ in size or channels");
  if (!(weight_of_b >= 0.0 && weight_of_b <= 1.0))
    throw std::invalid_argument("blend: weight_of_b: expected a number in [0, 1], got " +
                                sim::format_number(weight_of_b));
  Image mixed = a;
  for (std::size_t i = 0; i < mixed.pixels.size(); ++i)
    mixed.pixels[i] = to_grey((1.0 - weight_of_b) * a.pixels[i] + weight_of_b * b.pixels[i]);
  return mixed;
}

sim::Problems TextureSpec::validate() const {
  sim::Problems problems;
  switch (kind) {
    case TextureKind::value_noise: sim::append_nested(problems, "value_noise", value_noise.validate()); break;
    case TextureKind::random_tiles: sim::append_nested(problems, "random_tiles", random_tiles.validate()); break;
    case TextureKind::checker: sim::append_nested(problems, "checker", checker.validate()); break;
    case TextureKind::stripes: sim::append_nested(problems, "stripes", stripes.validate()); break;
    case TextureKind::file:
      if (file.empty()) problems.push_back("file: expected a file name, got an empty one");
      break;
  }
  return problems;
}

Image make_texture(const TextureSpec& spec, sim::RandomStream& stream) {
  sim::throw_if_any(spec.validate(), "texture");
  switch (spec.kind) {
    case TextureKind::value_noise: return value_noise(spec.value_noise, stream);
    case TextureKind::random_tiles: return random_tiles(spec.random_tiles, stream);
    case TextureKind::checker: return checker(spec.checker);
    case TextureKind::stripes: return stripes(spec.stripes);
    case TextureKind::file: return read_image(spec.file, 1);
  }
  throw std::logic_error("make_texture: unknown texture kind");
}

}  // namespace mite::render
