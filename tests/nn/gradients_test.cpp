// Finite-difference checks of every layer type's backward pass.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "tests/nn/gradient_check.hpp"

namespace mite::nn {
namespace {

using testing::check_gradients;
using testing::GradientCheckOptions;
using testing::random_tensor;

Tensor input_of(const Shape& shape, std::uint64_t seed) {
  sim::RandomStream random(seed, "test/gradient-check/input");
  return random_tensor(shape, random);
}

void randomise_parameters(Layer& layer, std::uint64_t seed) {
  sim::RandomStream random(seed, "test/gradient-check/params");
  for (StateEntry& p : parameters_of(layer))
    for (std::int64_t i = 0; i < p.value->numel(); ++i) (*p.value)[i] = static_cast<float>(random.uniform(-1, 1));
}

// Moves values at least `margin` away from the activation's kinks, where the derivative jumps.
Tensor away_from(Tensor t, const std::vector<float>& kinks, float margin) {
  for (std::int64_t i = 0; i < t.numel(); ++i)
    for (float k : kinks)
      if (std::abs(t[i] - k) < margin) t[i] = k + (t[i] < k ? -margin : margin);
  return t;
}

struct ConvCase {
  Conv2dParams params;
  bool bias;
  Shape input;
};

class ConvGradient : public ::testing::TestWithParam<ConvCase> {};

TEST_P(ConvGradient, MatchesFiniteDifferences) {
  const ConvCase c = GetParam();
  Conv2d conv(c.params, c.bias);
  randomise_parameters(conv, 3);
  check_gradients(conv, input_of(c.input, 4));
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, ConvGradient,
    ::testing::Values(ConvCase{{3, 4, 3, 2, 1, 1}, true, {2, 3, 5, 5}},    // stem-like, stride 2
                      ConvCase{{4, 6, 3, 1, 1, 2}, false, {1, 4, 4, 4}},   // grouped
                      ConvCase{{4, 4, 5, 1, 2, 4}, false, {2, 4, 4, 4}},   // depthwise 5x5
                      ConvCase{{3, 3, 3, 2, 1, 3}, true, {1, 3, 5, 4}},    // depthwise, stride 2
                      ConvCase{{5, 3, 1, 1, 0, 1}, true, {2, 5, 3, 3}},    // pointwise
                      ConvCase{{2, 3, 2, 3, 0, 1}, false, {1, 2, 7, 5}}));  // even kernel, stride 3

TEST(BatchNormGradient, TrainingModeMatchesFiniteDifferences) {
  BatchNorm2d bn(3);
  randomise_parameters(bn, 5);
  GradientCheckOptions o;
  o.mode = Mode::train;
  check_gradients(bn, input_of({3, 3, 2, 2}, 6), o);
}

TEST(BatchNormGradient, EvalModeMatchesFiniteDifferences) {
  BatchNorm2d bn(3);
  randomise_parameters(bn, 7);
  for (int c = 0; c < 3; ++c) {
    bn.running_mean[c] = 0.1f * static_cast<float>(c);
    bn.running_var[c] = 0.5f + static_cast<float>(c);
  }
  check_gradients(bn, input_of({2, 3, 2, 3}, 8));
}

TEST(BatchNormGradient, WorksOnFlatFeatures) {
  BatchNorm2d bn(4);
  randomise_parameters(bn, 9);
  GradientCheckOptions o;
  o.mode = Mode::train;
  check_gradients(bn, input_of({5, 4}, 10), o);
}

TEST(ActivationGradient, EveryKind) {
  // Vectors, not initializer_lists: a list's array would not outlive this declaration.
  const std::pair<Activation, std::vector<float>> cases[] = {
      {Activation::relu, {0.0f}},
      {Activation::relu6, {0.0f, 6.0f}},
      {Activation::hswish, {-3.0f, 3.0f}},
      {Activation::hsigmoid, {-3.0f, 3.0f}}};
  for (const auto& [kind, kinks] : cases) {
    SCOPED_TRACE(activation_name(kind));
    ActivationLayer layer(kind);
    sim::RandomStream random(11, "test/activation");
    check_gradients(layer, away_from(random_tensor({2, 3, 3, 3}, random, -7.0, 8.0), kinks, 0.05f));
  }
}

TEST(SqueezeExciteGradient, MatchesFiniteDifferences) {
  SqueezeExcite se(8, 2);
  randomise_parameters(se, 12);
  check_gradients(se, input_of({2, 8, 3, 3}, 13));
}

TEST(PoolGradient, AdaptiveAverageToOne) {
  AdaptiveAvgPool2d pool(1, 1);
  check_gradients(pool, input_of({2, 3, 4, 4}, 14));
}

TEST(PoolGradient, AdaptiveAverageUnevenWindows) {
  AdaptiveAvgPool2d pool(2, 3);
  check_gradients(pool, input_of({1, 2, 5, 4}, 15));
}

TEST(PoolGradient, FixedAverage) {
  AvgPool2d pool({2, 2, false});
  check_gradients(pool, input_of({1, 2, 4, 4}, 16));
}

TEST(PoolGradient, MaxCeilMode) {
  MaxPool2d pool({3, 2, true});
  // Distinct values far apart, so a finite-difference step never changes the argmax.
  Tensor x({1, 2, 6, 6});
  for (std::int64_t i = 0; i < x.numel(); ++i) x[i] = static_cast<float>((i * 37) % 72) * 0.1f;
  check_gradients(pool, x);
}

TEST(LinearGradient, WithAndWithoutBias) {
  for (bool bias : {true, false}) {
    Linear linear(6, 4, bias);
    randomise_parameters(linear, 17);
    check_gradients(linear, input_of({3, 6}, 18));
  }
}

TEST(LinearGradient, FlattensTrailingAxes) {
  Linear linear(8, 3, true);
  randomise_parameters(linear, 19);
  check_gradients(linear, input_of({2, 8, 1, 1}, 20));
}

TEST(DropoutGradient, TrainingMaskIsDifferentiated) {
  Dropout dropout(0.4);
  GradientCheckOptions o;
  o.mode = Mode::train;
  check_gradients(dropout, input_of({4, 10}, 21), o);
}

TEST(ResidualGradient, ShortcutAddsIdentityGradient) {
  auto body = std::make_unique<Sequential>();
  body->add(std::make_unique<Conv2d>(Conv2dParams{3, 3, 3, 1, 1, 1}, false));
  body->add(std::make_unique<ActivationLayer>(Activation::hswish));
  Residual block("conv", std::move(body), true);
  randomise_parameters(block, 22);
  check_gradients(block, input_of({1, 3, 4, 4}, 23));
}

TEST(ConcatGradient, BranchesSplitTheGradient) {
  Concat concat;
  concat.add("0", std::make_unique<Conv2d>(Conv2dParams{2, 3, 1, 1, 0, 1}, true));
  concat.add("1", std::make_unique<Conv2d>(Conv2dParams{2, 2, 3, 1, 1, 1}, true));
  randomise_parameters(concat, 24);
  check_gradients(concat, input_of({2, 2, 3, 3}, 25));
}

// Training mode: 1x1 convolutions run as products over pieces of the batch (16 images of 2x2
// per piece, so 20 images make a full piece and a partial one) and depthwise gradients are summed
// in chunks of 8 images; the gradients must still be the derivatives.
TEST(ConvGradient, TrainingBatchPiecesAndChunks) {
  const ConvCase cases[] = {{{3, 4, 1, 1, 0, 1}, true, {20, 3, 2, 2}},    // pointwise, two pieces
                            {{3, 2, 1, 1, 0, 1}, false, {3, 3, 1, 1}},    // pointwise on 1x1 maps
                            {{3, 3, 5, 1, 2, 3}, true, {10, 3, 2, 2}},    // depthwise, mostly padding
                            {{2, 2, 3, 2, 1, 2}, false, {9, 2, 5, 4}}};  // depthwise, stride 2
  for (const ConvCase& c : cases) {
    Conv2d conv(c.params, c.bias);
    randomise_parameters(conv, 5);
    GradientCheckOptions o;
    o.mode = Mode::train;
    check_gradients(conv, input_of(c.input, 6), o);
  }
}

TEST(NetworkGradient, InvertedResidualWithSqueezeExciteInTraining) {
  // The MicroBotNet block, end to end, with batch statistics.
  auto body = std::make_unique<Sequential>();
  body->add(std::make_unique<Conv2d>(Conv2dParams{4, 8, 1, 1, 0, 1}, false));
  body->add(std::make_unique<BatchNorm2d>(8));
  body->add(std::make_unique<ActivationLayer>(Activation::hswish));
  body->add(std::make_unique<Conv2d>(Conv2dParams{8, 8, 3, 1, 1, 8}, false));
  body->add(std::make_unique<BatchNorm2d>(8));
  body->add(std::make_unique<SqueezeExcite>(8, 2));
  body->add(std::make_unique<ActivationLayer>(Activation::hswish));
  body->add(std::make_unique<Conv2d>(Conv2dParams{8, 4, 1, 1, 0, 1}, false));
  body->add(std::make_unique<BatchNorm2d>(4));
  Residual block("conv", std::move(body), true);
  sim::RandomStream init(26, "test/init");
  block.initialise(init);
  GradientCheckOptions o;
  o.mode = Mode::train;
  check_gradients(block, input_of({2, 4, 3, 3}, 27), o);
}

// A layer whose backward is off by 10 %: the checker must notice.
class WrongGradient : public Layer {
 public:
  std::string kind() const override { return "wrong"; }
  Shape output_shape(const Shape& input) const override { return input; }
  Tensor forward(Tensor input, Mode) override {
    for (std::int64_t i = 0; i < input.numel(); ++i) input[i] *= 2.0f;
    return input;
  }
  Tensor backward(const Tensor& grad_output) override {
    Tensor g = grad_output;
    for (std::int64_t i = 0; i < g.numel(); ++i) g[i] *= 2.2f;
    return g;
  }
  void count(const Shape&, const std::string&, CountContext&) const override {}
};

TEST(GradientChecker, DetectsAWrongBackward) {
  WrongGradient layer;
  EXPECT_NONFATAL_FAILURE(check_gradients(layer, input_of({1, 4}, 28)), "gradient mismatches");
}

}  // namespace
}  // namespace mite::nn
