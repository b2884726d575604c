#pragma once
// Sensor noise on 8-bit images. Every random draw comes from a RandomStream the caller owns
// (one per camera, e.g. "robot/0/camera/noise"), in a fixed order: one walk step per frame,
// then per pixel in row-major order a shot-noise draw and a read-noise draw (each only when its
// model is enabled). All models add in real numbers; the sum is rounded to the nearest grey
// level and clipped to [0, 255] once.
#include <cstdint>
#include <vector>

#include "render/image.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::render {

// The paper's dynamic noise: before each frame sigma += X, X uniform in {-1, 0, 1}, clipped to
// [0, limit]. The frame's i.i.d. Gaussian read noise then has that sigma.
struct RandomWalkParams {
  bool enabled = false;
  double initial_sigma = 0.0;  // grey levels, in [0, limit]
  double limit = 30.0;         // L; the paper uses 15, 30, 45

  sim::Problems validate() const;
};

struct RandomWalkState {
  double sigma = 0.0;
};

RandomWalkState start_random_walk(const RandomWalkParams& params);
// One frame's step; returns the new sigma.
double step_random_walk(RandomWalkState& state, const RandomWalkParams& params,
                        sim::RandomStream& stream);

// How the per-frame noise draws its standard normals: the ziggurat method (sim/normal_ziggurat.hpp,
// about 4x faster) or the polar method of RandomStream::normal(). The same distribution, other
// values; the navigation experiments of docs/RESULTS.md pin the polar method, which drew them.
enum class NormalSampler { ziggurat, polar };

struct NoiseParams {
  NormalSampler sampler = NormalSampler::ziggurat;
  // Static i.i.d. Gaussian read noise (grey levels); unused while the random walk is enabled.
  double gaussian_sigma = 0.0;
  RandomWalkParams random_walk;
  // Shot noise: a pixel of grey level v collected v * electrons_per_level electrons, whose
  // Poisson spread is approximated by a Gaussian of sigma sqrt(v / electrons_per_level) grey
  // levels. 0 disables it.
  double electrons_per_level = 0.0;
  // Fixed-pattern noise, drawn once per camera: a per-pixel offset (grey levels, DSNU) and a
  // per-pixel relative gain error (PRNU), both Gaussian with these sigmas.
  double fixed_offset_sigma = 0.0;
  double fixed_gain_sigma = 0.0;

  sim::Problems validate() const;  // random walk problems are prefixed "random_walk/"
  bool fixed_pattern_enabled() const { return fixed_offset_sigma > 0.0 || fixed_gain_sigma > 0.0; }
};

struct FixedPattern {
  int width = 0;
  int height = 0;
  std::vector<float> offset;  // grey levels, per pixel
  std::vector<float> gain;    // multiplies the clean value, per pixel (1 + error)
};

// Draws a camera's fixed pattern; give it its own stream ("robot/0/camera/fixed_pattern") so
// enabling it does not shift the per-frame noise draws.
FixedPattern make_fixed_pattern(int width, int height, const NoiseParams& params,
                                sim::RandomStream& stream);

// The per-camera state carried between frames.
struct NoiseState {
  RandomWalkState walk;
  FixedPattern pattern;  // empty when fixed-pattern noise is disabled
};

NoiseState start_noise(int width, int height, const NoiseParams& params,
                       sim::RandomStream& pattern_stream);

// Adds one frame's noise to a grey `image` in place. Throws std::invalid_argument if the image
// is not grey or does not match the fixed pattern's size.
void apply_noise(Image& image, const NoiseParams& params, NoiseState& state,
                 sim::RandomStream& stream);

// Static i.i.d. Gaussian noise alone: clean + sigma * N(0, 1), rounded and clipped.
void add_gaussian_noise(Image& image, double sigma, sim::RandomStream& stream,
                        NormalSampler sampler = NormalSampler::ziggurat);

}  // namespace mite::render
