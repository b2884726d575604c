// Forward results against direct reference formulas, BN folding, state names, counts.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "tests/nn/gradient_check.hpp"

namespace mite::nn {
namespace {

using testing::random_tensor;

// Direct 7-loop convolution, the definition the fast paths must reproduce.
Tensor reference_conv(const Tensor& x, const Tensor& w, const Tensor* bias, const Conv2dParams& p) {
  Tensor y(conv2d_output_shape(x.shape(), p));
  const std::int64_t cin_g = p.in_channels / p.groups, cout_g = p.out_channels / p.groups;
  for (std::int64_t n = 0; n < y.dim(0); ++n)
    for (std::int64_t o = 0; o < y.dim(1); ++o)
      for (std::int64_t oy = 0; oy < y.dim(2); ++oy)
        for (std::int64_t ox = 0; ox < y.dim(3); ++ox) {
          double sum = bias ? (*bias)[o] : 0.0;
          const std::int64_t g = o / cout_g;
          for (std::int64_t ci = 0; ci < cin_g; ++ci)
            for (std::int64_t ky = 0; ky < p.kernel; ++ky)
              for (std::int64_t kx = 0; kx < p.kernel; ++kx) {
                const std::int64_t iy = oy * p.stride - p.padding + ky, ix = ox * p.stride - p.padding + kx;
                if (iy < 0 || ix < 0 || iy >= x.dim(2) || ix >= x.dim(3)) continue;
                sum += static_cast<double>(x.at(n, g * cin_g + ci, iy, ix)) * w.at(o, ci, ky, kx);
              }
          y.at(n, o, oy, ox) = static_cast<float>(sum);
        }
  return y;
}

TEST(Conv2d, FastPathsMatchTheDefinition) {
  const std::pair<Conv2dParams, Shape> cases[] = {
      {{3, 8, 3, 2, 1, 1}, {2, 3, 9, 8}},    {{8, 8, 5, 1, 2, 8}, {1, 8, 4, 4}},
      {{8, 8, 5, 2, 2, 8}, {2, 8, 8, 8}},    {{8, 16, 1, 1, 0, 1}, {2, 8, 3, 5}},
      {{6, 9, 3, 1, 0, 3}, {1, 6, 6, 6}},    {{16, 16, 3, 1, 1, 16}, {1, 16, 1, 1}}};
  sim::RandomStream random(1, "test/conv");
  for (const auto& [params, shape] : cases) {
    const Tensor x = random_tensor(shape, random);
    const Tensor w = random_tensor(conv2d_weight_shape(params), random);
    const Tensor b = random_tensor({params.out_channels}, random);
    Tensor y;
    conv2d_forward(x, w, &b, params, y);
    const Tensor expected = reference_conv(x, w, &b, params);
    ASSERT_EQ(y.shape(), expected.shape());
    for (std::int64_t i = 0; i < y.numel(); ++i) ASSERT_NEAR(y[i], expected[i], 1e-4) << "element " << i;
  }
}

// The per-output float loop over the zero-padded image, taps in (ky, kx) order from 0: what the
// depthwise path computed before it went channels-last, and what recorded inference results
// (golden hashes) depend on, bit for bit.
Tensor depthwise_per_output(const Tensor& x, const Tensor& w, const Conv2dParams& p) {
  Tensor y(conv2d_output_shape(x.shape(), p));
  const std::int64_t h = x.dim(2), wd = x.dim(3), ph = h + 2 * p.padding, pw = wd + 2 * p.padding;
  std::vector<float> padded(static_cast<std::size_t>(ph * pw));
  for (std::int64_t n = 0; n < y.dim(0); ++n)
    for (std::int64_t c = 0; c < y.dim(1); ++c) {
      std::fill(padded.begin(), padded.end(), 0.0f);
      for (std::int64_t iy = 0; iy < h; ++iy)
        for (std::int64_t ix = 0; ix < wd; ++ix)
          padded[static_cast<std::size_t>((iy + p.padding) * pw + ix + p.padding)] = x.at(n, c, iy, ix);
      for (std::int64_t oy = 0; oy < y.dim(2); ++oy)
        for (std::int64_t ox = 0; ox < y.dim(3); ++ox) {
          float sum = 0.0f;
          for (std::int64_t ky = 0; ky < p.kernel; ++ky)
            for (std::int64_t kx = 0; kx < p.kernel; ++kx)
              sum += w.at(c, 0, ky, kx) *
                     padded[static_cast<std::size_t>((oy * p.stride + ky) * pw + ox * p.stride + kx)];
          y.at(n, c, oy, ox) = sum;
        }
    }
  return y;
}

TEST(Conv2d, DepthwiseForwardIsThePerOutputSumBitForBit) {
  const std::pair<Conv2dParams, Shape> cases[] = {
      {{24, 24, 3, 2, 1, 24}, {3, 24, 16, 16}}, {{32, 32, 5, 2, 2, 32}, {2, 32, 8, 8}},
      {{40, 40, 5, 1, 2, 40}, {2, 40, 4, 4}},   {{24, 24, 5, 1, 2, 24}, {2, 24, 2, 2}},
      {{5, 5, 3, 1, 1, 5}, {1, 5, 7, 3}},       {{6, 6, 7, 3, 3, 6}, {1, 6, 9, 9}}};
  sim::RandomStream random(5, "test/conv/depthwise");
  for (const auto& [params, shape] : cases) {
    const Tensor x = random_tensor(shape, random);
    Tensor w = random_tensor(conv2d_weight_shape(params), random);
    for (int finite = 1; finite >= 0; --finite) {
      // A non-finite weight makes its products with the padding NaN: the padding taps must run.
      if (!finite) w[1] = std::numeric_limits<float>::infinity();
      Tensor y;
      conv2d_forward(x, w, nullptr, params, y);
      const Tensor expected = depthwise_per_output(x, w, params);
      ASSERT_EQ(y.shape(), expected.shape());
      EXPECT_EQ(0, std::memcmp(y.data(), expected.data(), sizeof(float) * static_cast<std::size_t>(y.numel())))
          << shape_string(shape) << " kernel " << params.kernel << (finite ? "" : ", infinite weight");
    }
  }
}

TEST(Conv2d, WholeBatchPointwiseMatchesPerImage) {
  // 2x2 maps: 16 images per piece, so 37 images make two full pieces and a partial one.
  sim::RandomStream random(6, "test/conv/pointwise");
  const Conv2dParams params{12, 20, 1, 1, 0, 1};
  for (const Shape& shape : {Shape{37, 12, 2, 2}, Shape{5, 12, 1, 1}, Shape{3, 12, 9, 9}}) {
    const Tensor x = random_tensor(shape, random);
    const Tensor w = random_tensor(conv2d_weight_shape(params), random);
    const Tensor b = random_tensor({params.out_channels}, random);
    Tensor per_image, whole;
    conv2d_forward(x, w, &b, params, per_image);
    conv2d_forward(x, w, &b, params, whole, true);
    ASSERT_EQ(whole.shape(), per_image.shape());
    for (std::int64_t i = 0; i < whole.numel(); ++i) ASSERT_NEAR(whole[i], per_image[i], 1e-5) << "element " << i;
  }
}

TEST(Conv2d, RejectsWrongChannelCount) {
  Conv2d conv({3, 4, 3, 1, 1, 1}, false);
  EXPECT_THROW(conv.forward(Tensor({1, 2, 5, 5}), Mode::eval), std::invalid_argument);
  EXPECT_THROW(Conv2d({3, 4, 3, 1, 1, 2}, false), std::invalid_argument);
}

TEST(Activation, ValuesAtKnownPoints) {
  Tensor x({6}, std::vector<float>{-4.0f, -3.0f, -1.5f, 0.0f, 1.5f, 7.0f});
  Tensor y;
  activation_forward(Activation::hswish, x, y);
  const float hswish[] = {0.0f, 0.0f, -1.5f * 1.5f / 6.0f, 0.0f, 1.5f * 4.5f / 6.0f, 7.0f};
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(y[i], hswish[i]);
  activation_forward(Activation::hsigmoid, x, y);
  const float hsigmoid[] = {0.0f, 0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(y[i], hsigmoid[i]);
  activation_forward(Activation::relu6, x, y);
  EXPECT_FLOAT_EQ(y[5], 6.0f);
  EXPECT_FLOAT_EQ(y[0], 0.0f);
}

TEST(BatchNorm, TrainingNormalisesAndUpdatesRunningStatistics) {
  BatchNorm2d bn(2);
  sim::RandomStream random(2, "test/bn");
  Tensor x = random_tensor({4, 2, 3, 3}, random, 2.0, 6.0);
  const Tensor y = bn.forward(x, Mode::train);
  for (int c = 0; c < 2; ++c) {
    double sum = 0, squares = 0, input_sum = 0;
    for (int n = 0; n < 4; ++n)
      for (int i = 0; i < 9; ++i) {
        sum += y[(n * 2 + c) * 9 + i];
        squares += y[(n * 2 + c) * 9 + i] * y[(n * 2 + c) * 9 + i];
        input_sum += x[(n * 2 + c) * 9 + i];
      }
    EXPECT_NEAR(sum / 36, 0.0, 1e-5);
    EXPECT_NEAR(squares / 36, 1.0, 1e-3);
    EXPECT_NEAR(bn.running_mean[c], 0.1 * input_sum / 36, 1e-5);
  }
  EXPECT_EQ(bn.num_batches_tracked, 1);
}

TEST(BatchNorm, FoldingIntoConvolutionGivesTheSameOutputs) {
  Sequential net;
  net.add(std::make_unique<Conv2d>(Conv2dParams{3, 6, 3, 2, 1, 1}, false));
  net.add(std::make_unique<BatchNorm2d>(6));
  net.add(std::make_unique<ActivationLayer>(Activation::hswish));
  net.add(std::make_unique<Conv2d>(Conv2dParams{6, 6, 3, 1, 1, 6}, true));
  net.add(std::make_unique<BatchNorm2d>(6));
  sim::RandomStream random(3, "test/fold");
  net.initialise(random);
  for (StateEntry& e : state_of(net)) {
    if (!e.value) continue;
    const bool variance = e.name.find("running_var") != std::string::npos;
    for (std::int64_t i = 0; i < e.value->numel(); ++i)
      (*e.value)[i] = static_cast<float>(variance ? random.uniform(0.5, 2.0) : random.uniform(-1.0, 1.0));
  }
  const Tensor x = random_tensor({2, 3, 8, 8}, random);
  const Tensor before = net.forward(x, Mode::eval);
  const ModelCounts unfolded = count_model(net, x.shape());
  net.fold_batchnorm();
  const Tensor after = net.forward(x, Mode::inference);
  ASSERT_EQ(before.shape(), after.shape());
  for (std::int64_t i = 0; i < before.numel(); ++i) EXPECT_NEAR(before[i], after[i], 1e-4);
  // Folding moves BN's per-element work into bias adds and leaves the MACs alone.
  const ModelCounts folded = count_model(net, x.shape());
  EXPECT_EQ(folded.macs, unfolded.macs);
  EXPECT_EQ(folded.elementwise.count("batchnorm"), 0u);
  EXPECT_EQ(folded.elementwise.at("bias_add"), unfolded.elementwise.at("batchnorm"));
}

TEST(Pool, AdaptiveWindowsFollowPyTorch) {
  // 5 -> 3: windows [0,2), [1,4), [3,5).
  Tensor x({1, 1, 1, 5}, std::vector<float>{1, 2, 3, 4, 5});
  Tensor y;
  adaptive_avg_pool_forward(x, 1, 3, y);
  EXPECT_FLOAT_EQ(y[0], 1.5f);
  EXPECT_FLOAT_EQ(y[1], 3.0f);
  EXPECT_FLOAT_EQ(y[2], 4.5f);
}

TEST(Pool, MaxPoolCeilModeShape) {
  // SqueezeNet's 32 -> 16 -> 8 -> 4 with kernel 3, stride 2, ceil mode.
  EXPECT_EQ(pool_output_shape({1, 64, 32, 32}, {3, 2, true}), (Shape{1, 64, 16, 16}));
  EXPECT_EQ(pool_output_shape({1, 64, 32, 32}, {3, 2, false}), (Shape{1, 64, 15, 15}));
}

TEST(State, NamesFollowTheContainerPaths) {
  Sequential net;
  auto body = std::make_unique<Sequential>();
  body->add(std::make_unique<Conv2d>(Conv2dParams{4, 4, 3, 1, 1, 4}, false));
  body->add(std::make_unique<BatchNorm2d>(4));
  body->add(std::make_unique<SqueezeExcite>(4, 1));
  net.add(std::make_unique<Residual>("conv", std::move(body), true));
  std::vector<std::string> names;
  for (const StateEntry& e : state_of(net)) names.push_back(e.name);
  const std::vector<std::string> expected{"0.conv.0.weight",       "0.conv.1.weight",     "0.conv.1.bias",
                                          "0.conv.1.running_mean", "0.conv.1.running_var", "0.conv.1.num_batches_tracked",
                                          "0.conv.2.fc.0.weight",  "0.conv.2.fc.2.weight"};
  EXPECT_EQ(names, expected);
}

TEST(Counts, ConvAndLinearFollowTheDefinitions) {
  Sequential net;
  net.add(std::make_unique<Conv2d>(Conv2dParams{3, 8, 3, 2, 1, 1}, true));
  net.add(std::make_unique<AdaptiveAvgPool2d>(1, 1));
  net.add(std::make_unique<Linear>(8, 10, true));
  const ModelCounts counts = count_model(net, {1, 3, 32, 32});
  ASSERT_EQ(counts.layers.size(), 3u);
  EXPECT_EQ(counts.layers[0].macs, 8 * 16 * 16 * 27);
  EXPECT_EQ(counts.layers[0].paper_macs, 8 * 16 * 16 * 28);
  EXPECT_EQ(counts.layers[1].paper_macs, 8 * (256 + 1));
  EXPECT_EQ(counts.layers[2].macs, 80);
  EXPECT_EQ(counts.layers[2].paper_macs, 10 * 16);
  EXPECT_EQ(counts.parameters, 8 * 28 + 90);
  EXPECT_EQ(counts.elementwise.at("pool_add"), 8 * 256);
  EXPECT_EQ(counts.peak_activation_bytes, (3 * 32 * 32 + 8 * 16 * 16) * 4);
}

TEST(Dropout, InverseScalingKeepsTheExpectation) {
  Dropout dropout(0.5);
  dropout.seed_streams(1, "d");
  const Tensor y = dropout.forward(Tensor({10000}, 1.0f), Mode::train);
  double sum = 0;
  int zeros = 0;
  for (std::int64_t i = 0; i < y.numel(); ++i) {
    sum += y[i];
    zeros += y[i] == 0.0f;
  }
  EXPECT_NEAR(sum / 10000, 1.0, 0.05);
  EXPECT_GT(zeros, 4500);
  EXPECT_LT(zeros, 5500);
  const Tensor e = dropout.forward(Tensor({5}, 1.0f), Mode::eval);
  for (std::int64_t i = 0; i < 5; ++i) EXPECT_EQ(e[i], 1.0f);
}

TEST(Inference, BackwardAfterInferenceForwardIsRefused) {
  Conv2d conv({1, 1, 1, 1, 0, 1}, false);
  conv.forward(Tensor({1, 1, 2, 2}), Mode::inference);
  EXPECT_THROW(conv.backward(Tensor({1, 1, 2, 2})), std::logic_error);
}

}  // namespace
}  // namespace mite::nn
