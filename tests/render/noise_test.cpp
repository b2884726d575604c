// Noise models: moments of the static Gaussian, the random walk's bounds and steps, shot and
// fixed-pattern behaviour, and that every draw comes from the given stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/noise.hpp"

namespace mite::render {
namespace {

struct Moments {
  double mean = 0, stddev = 0;
};

Moments moments_of_difference(const Image& noisy, std::uint8_t clean) {
  double sum = 0, sum2 = 0;
  for (std::uint8_t p : noisy.pixels) {
    const double d = static_cast<double>(p) - clean;
    sum += d;
    sum2 += d * d;
  }
  const double n = static_cast<double>(noisy.pixels.size());
  const double mean = sum / n;
  return {mean, std::sqrt(sum2 / n - mean * mean)};
}

TEST(StaticGaussian, MeanAndStandardDeviationOverManyPixels) {
  for (NormalSampler sampler : {NormalSampler::ziggurat, NormalSampler::polar}) {
    for (double sigma : {2.0, 10.0, 25.0}) {
      Image image = make_image(256, 256, 1, 128);  // mid-grey: 25 sigma clips almost nothing
      sim::RandomStream stream(11, "test/noise");
      add_gaussian_noise(image, sigma, stream, sampler);
      const Moments m = moments_of_difference(image, 128);
      // 65536 samples: the mean's standard error is sigma / 256. Rounding to integers adds
      // variance 1/12.
      EXPECT_NEAR(m.mean, 0.0, 4.0 * sigma / 256.0 + 0.01) << sigma;
      EXPECT_NEAR(m.stddev, std::sqrt(sigma * sigma + 1.0 / 12.0), 0.02 * sigma) << sigma;
    }
  }
}

// The polar sampler is RandomStream::normal()'s sequence (the draws the experiments pinned to
// it were made with); the ziggurat, the default, draws other values from the same stream.
TEST(StaticGaussian, ThePolarSamplerDrawsRandomStreamNormalsAndTheZigguratOthers) {
  const double sigma = 7.0;
  Image polar = make_image(64, 64, 1, 120);
  Image ziggurat = polar;
  Image by_hand = polar;
  sim::RandomStream s1(3, "cam"), s2(3, "cam"), s3(3, "cam");
  add_gaussian_noise(polar, sigma, s1, NormalSampler::polar);
  add_gaussian_noise(ziggurat, sigma, s2, NormalSampler::ziggurat);
  for (std::uint8_t& p : by_hand.pixels) {
    p = static_cast<std::uint8_t>(std::clamp(std::floor(p + sigma * s3.normal() + 0.5), 0.0, 255.0));
  }
  EXPECT_EQ(polar.pixels, by_hand.pixels);
  EXPECT_NE(ziggurat.pixels, polar.pixels);
  EXPECT_EQ(NoiseParams{}.sampler, NormalSampler::ziggurat);
}

TEST(StaticGaussian, ApplyNoiseMatchesAddGaussianNoise) {
  NoiseParams params;
  params.gaussian_sigma = 12.0;
  sim::RandomStream pattern_stream(1, "unused");
  NoiseState state = start_noise(64, 64, params, pattern_stream);
  Image a = make_image(64, 64, 1, 100);
  Image b = a;
  sim::RandomStream s1(5, "cam"), s2(5, "cam");
  apply_noise(a, params, state, s1);
  add_gaussian_noise(b, 12.0, s2);
  EXPECT_EQ(a.pixels, b.pixels);
}

TEST(StaticGaussian, ClipsAndQuantises) {
  Image dark = make_image(100, 100, 1, 0);
  sim::RandomStream stream(2, "test/clip");
  add_gaussian_noise(dark, 50.0, stream);
  int zeros = 0;
  for (std::uint8_t p : dark.pixels) zeros += p == 0;
  // Half the draws are negative and clip to 0 (plus those rounding to 0).
  EXPECT_NEAR(zeros / 10000.0, 0.5 + 0.004, 0.03);
}

TEST(RandomWalk, StaysInRangeAndMovesAtMostOnePerFrame) {
  for (double limit : {15.0, 30.0, 45.0}) {
    RandomWalkParams params{true, 0.0, limit};
    RandomWalkState state = start_random_walk(params);
    sim::RandomStream stream(4, "test/walk");
    int at_zero = 0, at_limit = 0, moves[3] = {0, 0, 0};
    double previous = state.sigma;
    for (int frame = 0; frame < 20000; ++frame) {
      const double sigma = step_random_walk(state, params, stream);
      ASSERT_GE(sigma, 0.0);
      ASSERT_LE(sigma, limit);
      ASSERT_LE(std::abs(sigma - previous), 1.0);
      ASSERT_EQ(sigma, std::floor(sigma));  // integer steps from an integer start
      ++moves[static_cast<int>(sigma - previous) + 1];
      at_zero += sigma == 0.0;
      at_limit += sigma == limit;
      previous = sigma;
    }
    // The walk visits both bounds and moves in all three ways.
    EXPECT_GT(at_zero, 0) << limit;
    EXPECT_GT(at_limit, 0) << limit;
    for (int k = 0; k < 3; ++k) EXPECT_GT(moves[k], 20000 / 5) << limit;
  }
}

TEST(RandomWalk, FrameNoiseFollowsTheWalkSigma) {
  NoiseParams params;
  params.random_walk = {true, 20.0, 30.0};
  sim::RandomStream pattern_stream(1, "unused");
  NoiseState state = start_noise(256, 256, params, pattern_stream);
  sim::RandomStream stream(9, "test/walk-frames");
  for (int frame = 0; frame < 5; ++frame) {
    Image image = make_image(256, 256, 1, 128);
    apply_noise(image, params, state, stream);
    const Moments m = moments_of_difference(image, 128);
    EXPECT_NEAR(m.stddev, std::sqrt(state.walk.sigma * state.walk.sigma + 1.0 / 12.0),
                0.02 * state.walk.sigma + 0.05);
  }
}

TEST(ShotNoise, VarianceGrowsWithSignal) {
  NoiseParams params;
  params.electrons_per_level = 4.0;
  sim::RandomStream pattern_stream(1, "unused");
  NoiseState state = start_noise(256, 256, params, pattern_stream);
  sim::RandomStream stream(3, "test/shot");
  for (std::uint8_t level : {16, 64, 200}) {
    Image image = make_image(256, 256, 1, level);
    apply_noise(image, params, state, stream);
    const Moments m = moments_of_difference(image, level);
    const double sigma = std::sqrt(level / 4.0);
    EXPECT_NEAR(m.stddev, std::sqrt(sigma * sigma + 1.0 / 12.0), 0.03 * sigma + 0.02)
        << int(level);
    EXPECT_NEAR(m.mean, 0.0, 0.1) << int(level);
  }
}

TEST(FixedPattern, SameOffsetsEveryFrame) {
  NoiseParams params;
  params.fixed_offset_sigma = 6.0;
  sim::RandomStream pattern_stream(8, "test/pattern");
  NoiseState state = start_noise(64, 32, params, pattern_stream);
  sim::RandomStream stream(8, "test/frames");
  Image first = make_image(64, 32, 1, 100);
  Image second = first;
  apply_noise(first, params, state, stream);
  apply_noise(second, params, state, stream);
  EXPECT_EQ(first.pixels, second.pixels);  // no temporal noise enabled: only the pattern
  const Moments m = moments_of_difference(first, 100);
  EXPECT_NEAR(m.stddev, 6.0, 0.6);
  Image wrong_size = make_image(32, 32, 1, 100);
  EXPECT_THROW(apply_noise(wrong_size, params, state, stream), std::invalid_argument);
}

TEST(Noise, SameStreamSameBitsAndValidationNamesFields) {
  NoiseParams params;
  params.gaussian_sigma = 7.5;
  params.electrons_per_level = 2.0;
  params.fixed_gain_sigma = 0.02;
  const auto run = [&params] {
    sim::RandomStream pattern_stream(42, "robot/0/camera/fixed_pattern");
    sim::RandomStream stream(42, "robot/0/camera/noise");
    NoiseState state = start_noise(32, 32, params, pattern_stream);
    Image image = make_image(32, 32, 1, 90);
    apply_noise(image, params, state, stream);
    return image.pixels;
  };
  EXPECT_EQ(run(), run());

  NoiseParams bad;
  bad.gaussian_sigma = -1.0;
  bad.random_walk = {true, 50.0, 30.0};
  const sim::Problems problems = bad.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "gaussian_sigma: expected a number in [0, 255], got -1");
  EXPECT_EQ(problems[1], "random_walk/initial_sigma: expected a number in [0, 30], got 50");
  sim::RandomStream stream(1, "x");
  EXPECT_THROW(start_noise(8, 8, bad, stream), std::invalid_argument);
}

}  // namespace
}  // namespace mite::render
