#include "render/noise.hpp"

#include "sim/normal_ziggurat.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <cmath>
#include <stdexcept>

namespace mite::render {

namespace {

// Rounds half up and clamps to [0, 255]: floor(value + 0.5), clamped, for every finite value.
// Truncation is floor for the non-negative sums left by the clamp, and needs no libm call, so
// the loops calling this vectorise.
std::uint8_t quantise(double value) {
  return static_cast<std::uint8_t>(static_cast<int>(std::clamp(value + 0.5, 0.0, 255.0)));
}

// Calls visit(i, draws) for pixels i = 0 .. count-1, where draws points at the pixel's
// draws_per_pixel standard normals, drawn from `stream` by `sampler` in pixel order, in chunks.
template <typename Visit>
void with_normals_per_pixel(std::size_t count, std::size_t draws_per_pixel, NormalSampler sampler,
                            sim::RandomStream& stream, Visit visit) {
  constexpr std::size_t kChunk = 512;
  std::array<double, 2 * kChunk> draws;
  for (std::size_t start = 0; start < count; start += kChunk) {
    const std::size_t n = std::min(kChunk, count - start);
    const std::span<double> chunk(draws.data(), n * draws_per_pixel);
    if (sampler == NormalSampler::ziggurat) {
      sim::fill_normal_ziggurat(stream, chunk);
    } else {
      stream.fill_normal(chunk);
    }
    for (std::size_t k = 0; k < n; ++k) visit(start + k, draws.data() + k * draws_per_pixel);
  }
}

// pixel += sigma * a standard normal, each pixel in order.
void add_normals(Image& image, double sigma, NormalSampler sampler, sim::RandomStream& stream) {
  std::uint8_t* pixels = image.pixels.data();
  with_normals_per_pixel(image.pixels.size(), 1, sampler, stream, [pixels, sigma](std::size_t i, const double* draw) {
    pixels[i] = quantise(pixels[i] + sigma * *draw);
  });
}

void check_grey(const Image& image) {
  if (image.channels != 1)
    throw std::invalid_argument("noise: expected a grey image (channels = 1), got channels = " +
                                std::to_string(image.channels));
}

}  // namespace

sim::Problems RandomWalkParams::validate() const {
  sim::Problems problems;
  sim::require_in(problems, "limit", limit, 0.0, 255.0);
  if (limit >= 0.0 && limit <= 255.0)
    sim::require_in(problems, "initial_sigma", initial_sigma, 0.0, limit);
  return problems;
}

RandomWalkState start_random_walk(const RandomWalkParams& params) {
  return RandomWalkState{params.initial_sigma};
}

double step_random_walk(RandomWalkState& state, const RandomWalkParams& params,
                        sim::RandomStream& stream) {
  const double shift = static_cast<double>(stream.uniform_int(-1, 1));
  state.sigma = std::clamp(state.sigma + shift, 0.0, params.limit);
  return state.sigma;
}

sim::Problems NoiseParams::validate() const {
  sim::Problems problems;
  sim::require_in(problems, "gaussian_sigma", gaussian_sigma, 0.0, 255.0);
  sim::append_nested(problems, "random_walk", random_walk.validate());
  sim::require_in(problems, "electrons_per_level", electrons_per_level, 0.0, 1e9);
  sim::require_in(problems, "fixed_offset_sigma", fixed_offset_sigma, 0.0, 255.0);
  sim::require_in(problems, "fixed_gain_sigma", fixed_gain_sigma, 0.0, 1.0);
  return problems;
}

FixedPattern make_fixed_pattern(int width, int height, const NoiseParams& params,
                                sim::RandomStream& stream) {
  sim::throw_if_any(params.validate(), "noise");
  FixedPattern pattern{width, height, {}, {}};
  const std::size_t count = static_cast<std::size_t>(width) * height;
  pattern.offset.resize(count);
  pattern.gain.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    pattern.offset[i] = static_cast<float>(params.fixed_offset_sigma * stream.normal());
    pattern.gain[i] = static_cast<float>(1.0 + params.fixed_gain_sigma * stream.normal());
  }
  return pattern;
}

NoiseState start_noise(int width, int height, const NoiseParams& params,
                       sim::RandomStream& pattern_stream) {
  sim::throw_if_any(params.validate(), "noise");
  NoiseState state;
  state.walk = start_random_walk(params.random_walk);
  if (params.fixed_pattern_enabled())
    state.pattern = make_fixed_pattern(width, height, params, pattern_stream);
  return state;
}

void apply_noise(Image& image, const NoiseParams& params, NoiseState& state,
                 sim::RandomStream& stream) {
  check_grey(image);
  const bool use_pattern = !state.pattern.offset.empty();
  if (use_pattern && (state.pattern.width != image.width || state.pattern.height != image.height))
    throw std::invalid_argument("noise: fixed pattern is " + std::to_string(state.pattern.width) +
                                "x" + std::to_string(state.pattern.height) + ", image is " +
                                std::to_string(image.width) + "x" + std::to_string(image.height));
  const double read_sigma = params.random_walk.enabled
                                ? step_random_walk(state.walk, params.random_walk, stream)
                                : params.gaussian_sigma;
  const bool use_shot = params.electrons_per_level > 0.0;
  const bool use_read = read_sigma > 0.0;
  if (!use_pattern && !use_shot && !use_read) return;
  if (!use_pattern && !use_shot) return add_normals(image, read_sigma, params.sampler, stream);  // the common case, one draw a pixel
  // Per pixel, in this order: shot noise's draw, then read noise's.
  const std::size_t draws_per_pixel = (use_shot ? 1 : 0) + (use_read ? 1 : 0);
  with_normals_per_pixel(image.pixels.size(), draws_per_pixel, params.sampler, stream, [&](std::size_t i, const double* draw) {
    double value = image.pixels[i];
    if (use_pattern) value = value * state.pattern.gain[i] + state.pattern.offset[i];
    if (use_shot) value += std::sqrt(std::max(value, 0.0) / params.electrons_per_level) * *draw++;
    if (use_read) value += read_sigma * *draw;
    image.pixels[i] = quantise(value);
  });
}

void add_gaussian_noise(Image& image, double sigma, sim::RandomStream& stream, NormalSampler sampler) {
  check_grey(image);
  if (!(sigma >= 0.0 && std::isfinite(sigma)))
    throw std::invalid_argument("noise: gaussian_sigma: expected a number >= 0, got " +
                                sim::format_number(sigma));
  add_normals(image, sigma, sampler, stream);
}

}  // namespace mite::render
