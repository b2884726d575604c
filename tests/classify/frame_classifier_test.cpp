// Frames to network inputs: crop, area resample, channel conversion, centring; a classification
// reports its costs.
#include <gtest/gtest.h>

#include "autonomy/classify/frame_classifier.hpp"

namespace mite::classify {
namespace {

TEST(FrameInput, CropIsAreaAveragedAndCentred) {
  // 8x4 grey frame: left half 0, right half 200.
  std::vector<std::uint8_t> pixels(32);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) pixels[static_cast<std::size_t>(y * 8 + x)] = x < 4 ? 0 : 200;
  ModelSpec spec;
  spec.input_channels = 1;
  spec.input_size = 4;
  const FrameView frame{pixels, 8, 4, 1};
  const nn::Tensor whole = frame_to_input(frame, {}, spec, {0, 0.0f, 1.0f});
  EXPECT_FLOAT_EQ(whole.at(0, 0, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(whole.at(0, 0, 3, 3), 200.0f / 255.0f);
  // A crop straddling the edge: columns 3..4 -> average of 0 and 200.
  const nn::Tensor edge = frame_to_input(frame, {3, 0, 2, 4}, spec, {0, 0.0f, 1.0f}, {2});
  EXPECT_FLOAT_EQ(edge.at(0, 0, 0, 0), 0.0f);  // border
  EXPECT_FLOAT_EQ(edge.at(0, 0, 1, 1), 0.0f);  // column 3
  EXPECT_FLOAT_EQ(edge.at(0, 0, 1, 2), 200.0f / 255.0f);
  EXPECT_THROW(frame_to_input(frame, {9, 0, 2, 2}, spec, {}), std::invalid_argument);
}

TEST(FrameInput, RgbFramesFeedGreyNetworksWithTheChannelMean) {
  const std::vector<std::uint8_t> pixels{30, 60, 90, 30, 60, 90, 30, 60, 90, 30, 60, 90};
  ModelSpec spec;
  spec.input_channels = 1;
  spec.input_size = 2;
  const nn::Tensor x = frame_to_input({pixels, 2, 2, 3}, {}, spec, {0, 0.0f, 1.0f});
  EXPECT_FLOAT_EQ(x.at(0, 0, 1, 0), 60.0f / 255.0f);
}

TEST(FrameClassifier, ReportsLabelProbabilitiesAndCosts) {
  Classifier c;
  c.spec.input_channels = 1;
  c.spec.width = 0.25;
  c.preprocess = {32, 0.286f, 0.353f};
  c.model = build_initialised_model(c.spec, 3);
  std::vector<std::uint8_t> pixels(64 * 48, 128);
  const FrameClassification r = classify_frame(c, {pixels, 64, 48, 1}, {10, 5, 40, 40}, {28});
  ASSERT_EQ(r.probabilities.size(), 10u);
  float total = 0;
  for (float p : r.probabilities) total += p;
  EXPECT_NEAR(total, 1.0f, 1e-5);
  EXPECT_GE(r.label, 0);
  EXPECT_EQ(r.pixels_read, 40 * 40);
  ASSERT_NE(r.network, nullptr);
  EXPECT_EQ(r.network->macs, nn::count_model(*c.model, {1, 1, 32, 32}).macs);
}

}  // namespace
}  // namespace mite::classify
