// int8 post-training quantisation: parameter choice, per-layer error bounds, whole-model agreement.
#include <gtest/gtest.h>

#include <cstring>

#include "autonomy/nn/quantize.hpp"
#include "tests/nn/gradient_check.hpp"

namespace mite::nn {
namespace {

using testing::random_tensor;

TEST(Int8, ActivationRangeKeepsZeroExact) {
  const QuantParams relu6 = choose_activation_quant(0.0f, 6.0f);
  EXPECT_FLOAT_EQ(relu6.scale, 6.0f / 255.0f);
  EXPECT_EQ(relu6.zero_point, -128);
  const QuantParams positive = choose_activation_quant(2.0f, 4.0f);  // widened to [0, 4]
  EXPECT_FLOAT_EQ(positive.scale, 4.0f / 255.0f);
  const QuantParams symmetric = choose_activation_quant(-1.0f, 1.0f);
  // Both ends of the calibrated range stay representable: the integer zero point moves them by
  // at most half a step.
  EXPECT_EQ(symmetric.zero_point, -1);  // round(-128 + 127.5), half away from zero
  EXPECT_LE((-128 - symmetric.zero_point) * symmetric.scale, -1.0f + symmetric.scale * 0.5001f);
  EXPECT_GE((127 - symmetric.zero_point) * symmetric.scale, 1.0f);
}

TEST(Int8, PerChannelWeightsUseTheFullRange) {
  Tensor w({2, 3}, std::vector<float>{0.5f, -1.0f, 0.25f, 0.01f, 0.02f, -0.04f});
  const Int8Weights q = quantize_weights_per_channel(w);
  EXPECT_EQ(q.values[1], -127);
  EXPECT_EQ(q.values[5], -127);  // the small channel gets its own scale
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(q.values[static_cast<std::size_t>(i)] * q.scales[static_cast<std::size_t>(i / 3)], w[i], q.scales[static_cast<std::size_t>(i / 3)] / 2 + 1e-7);
}

float max_abs(const Tensor& t) {
  float m = 0;
  for (float v : t.values()) m = std::max(m, std::abs(v));
  return m;
}

TEST(Int8, ConvolutionsStayWithinTheQuantisationError) {
  const Conv2dParams cases[] = {{4, 6, 3, 2, 1, 1}, {6, 6, 5, 1, 2, 6}, {6, 8, 1, 1, 0, 1}};
  sim::RandomStream random(1, "test/int8");
  for (const Conv2dParams& p : cases) {
    Conv2d conv(p, true);
    conv.initialise(random);
    for (std::int64_t c = 0; c < p.out_channels; ++c) conv.bias[c] = static_cast<float>(random.uniform(-0.5, 0.5));
    const Tensor x = random_tensor({2, p.in_channels, 6, 6}, random, -1.0, 3.0);
    const Tensor expected = conv.forward(x, Mode::inference);
    Int8Conv2d quantised(conv, choose_activation_quant(-1.0f, 3.0f));
    const Tensor got = quantised.forward(x, Mode::inference);
    ASSERT_EQ(got.shape(), expected.shape());
    const float range = max_abs(expected);
    for (std::int64_t i = 0; i < got.numel(); ++i) ASSERT_NEAR(got[i], expected[i], 0.03f * range) << i;
    EXPECT_THROW(quantised.forward(x, Mode::train), std::logic_error);
  }
}

TEST(Int8, LongSumsAreExactIntegers) {
  // 1100 inputs: more than one exact 512-term chunk of the float GEMM.
  sim::RandomStream random(2, "test/int8/long");
  Linear linear(1100, 3, true);
  linear.initialise(random);
  for (std::int64_t i = 0; i < linear.weight.numel(); ++i) linear.weight[i] = static_cast<float>(random.uniform(-1, 1));
  const QuantParams q = choose_activation_quant(-2.0f, 2.0f);
  Int8Linear quantised(linear, q);
  const Tensor x = random_tensor({2, 1100}, random, -2.0, 2.0);
  const Tensor y = quantised.forward(x, Mode::inference);
  const Int8Weights& w = quantised.weights();
  for (std::int64_t b = 0; b < 2; ++b)
    for (std::int64_t o = 0; o < 3; ++o) {
      std::int64_t exact = 0;
      for (std::int64_t i = 0; i < 1100; ++i)
        exact += static_cast<std::int64_t>(quantize_activation(x[b * 1100 + i], q) - q.zero_point) *
                 w.values[static_cast<std::size_t>(o * 1100 + i)];
      const float expected = static_cast<float>(exact) * (q.scale * w.scales[static_cast<std::size_t>(o)]) + linear.bias[o];
      EXPECT_EQ(y[b * 3 + o], expected);
    }
}

Sequential small_network(std::uint64_t seed) {
  Sequential net;
  net.add(std::make_unique<Conv2d>(Conv2dParams{1, 8, 3, 2, 1, 1}, false));
  net.add(std::make_unique<BatchNorm2d>(8));
  net.add(std::make_unique<ActivationLayer>(Activation::hswish));
  net.add(std::make_unique<Conv2d>(Conv2dParams{8, 8, 3, 1, 1, 8}, false));
  net.add(std::make_unique<BatchNorm2d>(8));
  net.add(std::make_unique<SqueezeExcite>(8, 2));
  net.add(std::make_unique<ActivationLayer>(Activation::relu));
  net.add(std::make_unique<AdaptiveAvgPool2d>(1, 1));
  net.add(std::make_unique<Linear>(8, 5, true));
  sim::RandomStream random(seed, "test/int8/net");
  net.initialise(random);
  for (StateEntry& e : state_of(net))
    if (e.name.find("running_var") != std::string::npos) e.value->fill(0.5f);
  return net;
}

TEST(Int8, QuantisedModelAgreesWithFloatAndCountsInt8Macs) {
  Sequential reference = small_network(3), quantised = small_network(3);
  sim::RandomStream random(4, "test/int8/data");
  std::vector<Tensor> calibration;
  for (int i = 0; i < 4; ++i) calibration.push_back(random_tensor({8, 1, 12, 12}, random));
  const ModelCounts float_counts = count_model(reference, {1, 1, 12, 12});
  quantize_int8(quantised, calibration);
  const Tensor x = random_tensor({16, 1, 12, 12}, random);
  const Tensor a = reference.forward(x, Mode::inference), b = quantised.forward(x, Mode::inference);
  const float range = max_abs(a);
  for (std::int64_t i = 0; i < a.numel(); ++i) EXPECT_NEAR(a[i], b[i], 0.05f * range);
  const ModelCounts int8_counts = count_model(quantised, {1, 1, 12, 12});
  EXPECT_EQ(int8_counts.macs, float_counts.macs);
  EXPECT_EQ(int8_counts.ops.macs_int8, float_counts.macs);
  EXPECT_EQ(int8_counts.ops.macs_fp32, 0);
  EXPECT_GT(int8_counts.elementwise.at("quantize"), 0);
  // Integer accumulation makes the result independent of summation order: rerun gives the same bits.
  const Tensor again = quantised.forward(x, Mode::inference);
  EXPECT_EQ(0, std::memcmp(again.data(), b.data(), b.numel() * sizeof(float)));
  EXPECT_THROW(quantize_int8(reference, {}), std::invalid_argument);
}

}  // namespace
}  // namespace mite::nn
