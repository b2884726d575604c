// Training: a small model memorises 64 images; a fixed seed gives the same weights bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "autonomy/classify/models.hpp"
#include "autonomy/classify/trainer.hpp"
#include "autonomy/nn/parallel.hpp"

namespace mite::classify {
namespace {

// 64 noise images with random labels: only memorisation can fit them.
ImageDataset random_images(std::int64_t n, std::int64_t size, std::uint64_t seed) {
  sim::RandomStream random(seed, "test/trainer/images");
  ImageDataset data;
  data.channels = 1;
  data.height = data.width = size;
  for (std::int64_t i = 0; i < n * size * size; ++i) data.pixels.push_back(static_cast<std::uint8_t>(random.uniform_index(256)));
  for (std::int64_t i = 0; i < n; ++i) data.labels.push_back(static_cast<std::uint8_t>(random.uniform_index(10)));
  return data;
}

ModelSpec small_microbotnet() {
  ModelSpec spec;
  spec.width = 0.25;
  spec.input_channels = 1;
  spec.input_size = 16;
  spec.dropout = 0.0;
  return spec;
}

TEST(Trainer, SmallModelOverfits64ImagesToFullAccuracy) {
  const ImageDataset data = random_images(64, 16, 1);
  auto model = build_initialised_model(small_microbotnet(), 2);
  TrainConfig config;
  config.epochs = 80;
  config.batch_size = 64;
  config.optimizer = OptimizerKind::adam;
  config.adam.learning_rate = 1e-2;
  config.schedule = ScheduleKind::cosine;  // settles the weights, so running statistics catch up
  config.preprocess = {0, 0.5f, 0.25f};
  const std::vector<EpochReport> reports = train_classifier(*model, data, nullptr, config);
  EXPECT_LT(reports.back().loss, reports.front().loss);
  EXPECT_EQ(reports.back().accuracy, 1.0);
  // Also with running statistics and no dropout, as a robot would run it.
  EXPECT_EQ(evaluate(*model, data, config.preprocess).top1, 1.0);
}

std::vector<float> weights_after_training(std::uint64_t seed) {
  const ImageDataset data = random_images(24, 16, 3);
  auto model = build_initialised_model(small_microbotnet(), seed);
  TrainConfig config;
  config.epochs = 2;
  config.batch_size = 20;  // several backward chunks of 8 images, and a partial one
  config.sgd = {0.05, 0.9, 5e-4, false};
  config.augmentation = {2, true, 8.0};
  config.seed = seed;
  train_classifier(*model, data, nullptr, config);
  std::vector<float> all;
  for (const nn::StateEntry& e : nn::state_of(*model))
    if (e.value) all.insert(all.end(), e.value->values().begin(), e.value->values().end());
  return all;
}

TEST(Trainer, FixedSeedIsBitReproducible) {
  const std::vector<float> a = weights_after_training(5), b = weights_after_training(5), c = weights_after_training(6);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
  EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(float)));
}

TEST(Trainer, ThreadCountDoesNotChangeABit) {
  const std::vector<float> one = weights_after_training(5);
  nn::set_thread_count(2);
  const std::vector<float> two = weights_after_training(5);
  nn::set_thread_count(3);
  const std::vector<float> three = weights_after_training(5);
  nn::set_thread_count(1);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.data(), three.data(), one.size() * sizeof(float)));
}

// The shipped network's shape (x0.32, 1x32x32, dropout on) for a few SGD steps at a batch that
// spans several pieces of the training kernels: 1x1 convolutions on 2x2 maps gather 16 images
// per piece and on 1x1 maps 64, so 70 images make partial pieces at both; depthwise gradients
// sum chunks of 8. Every weight and running statistic must come out the same on 1 and 2 threads.
std::vector<float> microbotnet_x032_after_steps(int threads) {
  nn::set_thread_count(threads);
  ModelSpec spec;
  spec.input_channels = 1;
  auto model = build_initialised_model(spec, 11);
  model->seed_streams(11, "");
  nn::Sgd optimizer(nn::parameters_of(*model), {0.05, 0.9, 5e-4, true});
  sim::RandomStream random(12, "test/trainer/x032");
  const std::int64_t batch = 70;
  nn::Tensor images(input_shape(spec, batch));
  std::vector<std::int64_t> labels(static_cast<std::size_t>(batch));
  for (int step = 0; step < 3; ++step) {
    for (std::int64_t i = 0; i < images.numel(); ++i) images[i] = static_cast<float>(random.uniform(-1.0, 2.0));
    for (std::int64_t& label : labels) label = static_cast<std::int64_t>(random.uniform_index(10));
    train_step(*model, optimizer, images, labels);
  }
  nn::set_thread_count(1);
  std::vector<float> all;
  for (const nn::StateEntry& e : nn::state_of(*model))
    if (e.value) all.insert(all.end(), e.value->values().begin(), e.value->values().end());
  return all;
}

TEST(Trainer, MicroBotNetX032StepsAreTheSameOnOneAndTwoThreads) {
  const std::vector<float> one = microbotnet_x032_after_steps(1), two = microbotnet_x032_after_steps(2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(float)));
  // And the steps did something: the weights moved away from their initial values.
  ModelSpec spec;
  spec.input_channels = 1;
  auto initial = build_initialised_model(spec, 11);
  std::vector<float> start;
  for (const nn::StateEntry& e : nn::state_of(*initial))
    if (e.value) start.insert(start.end(), e.value->values().begin(), e.value->values().end());
  ASSERT_EQ(start.size(), one.size());
  EXPECT_NE(0, std::memcmp(start.data(), one.data(), one.size() * sizeof(float)));
}

TEST(Trainer, AugmentationShiftsFlipsAndAddsNoise) {
  sim::RandomStream random(1, "test/augment");
  const std::vector<float> image{1, 2, 3, 4}, mirrored{4, 3, 2, 1};
  int flips = 0;
  for (int i = 0; i < 40; ++i) {
    nn::Tensor t({1, 1, 1, 4}, image);
    augment(t, {0, true, 0.0}, 0.0f, 1.0f, random);
    ASSERT_TRUE(t.values() == image || t.values() == mirrored);
    flips += t.values() == mirrored;
  }
  EXPECT_GT(flips, 5);
  EXPECT_LT(flips, 35);
  for (int i = 0; i < 20; ++i) {
    nn::Tensor t({1, 1, 1, 4}, image);
    augment(t, {3, false, 0.0}, -1.0f, 1.0f, random);
    // A shift keeps a contiguous run of the original row, in order, and fills with background.
    std::vector<float> kept;
    for (float v : t.values())
      if (v != -1.0f) kept.push_back(v);
    for (std::size_t k = 1; k < kept.size(); ++k) EXPECT_EQ(kept[k], kept[k - 1] + 1.0f);
  }
  nn::Tensor noisy({1, 1, 8, 8}, 0.0f);
  augment(noisy, {0, false, 25.5}, 0.0f, 1.0f / 255.0f, random);
  double energy = 0;
  for (float v : noisy.values()) energy += v * v;
  EXPECT_NEAR(std::sqrt(energy / 64), 0.1, 0.04);
}

}  // namespace
}  // namespace mite::classify
