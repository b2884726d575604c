#include "autonomy/nn/activation.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

#include "autonomy/nn/parallel.hpp"

namespace mite::nn {
namespace {

inline float relu6(float x) { return std::min(std::max(x, 0.0f), 6.0f); }

// c ? a : b without a branch: GCC will not if-convert float conditionals while floating-point
// traps are honoured, so the gradient loops would stay scalar; integer masks vectorise.
inline float pick(bool c, float a, float b) {
  const std::uint32_t mask = 0u - static_cast<std::uint32_t>(c);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) | (std::bit_cast<std::uint32_t>(b) & ~mask));
}

// Elements per parallel work item: small enough that the 2x2 maps of a batch split over two
// threads evenly (element-wise work: any split gives the same values).
constexpr std::int64_t kBlock = 4096;

// Runs body(first, last) over [0, n) in fixed blocks (element-wise work: any split is exact).
template <typename Body>
void for_blocks(std::int64_t n, Body body) {
  parallel_for((n + kBlock - 1) / kBlock, [&](std::int64_t block) { body(block * kBlock, std::min(n, (block + 1) * kBlock)); });
}

template <typename F>
void map(const Tensor& input, Tensor& output, F f) {
  if (&output != &input && output.shape() != input.shape()) output = Tensor(input.shape());
  const float* x = input.data();
  float* y = output.data();
  for_blocks(input.numel(), [&](std::int64_t first, std::int64_t last) {
    for (std::int64_t i = first; i < last; ++i) y[i] = f(x[i]);
  });
}

}  // namespace

std::string activation_name(Activation kind) {
  switch (kind) {
    case Activation::relu: return "relu";
    case Activation::relu6: return "relu6";
    case Activation::hswish: return "hswish";
    case Activation::hsigmoid: return "hsigmoid";
  }
  throw std::invalid_argument("unknown activation");
}

void activation_forward(Activation kind, const Tensor& input, Tensor& output) {
  switch (kind) {
    case Activation::relu: map(input, output, [](float x) { return std::max(x, 0.0f); }); return;
    case Activation::relu6: map(input, output, [](float x) { return relu6(x); }); return;
    case Activation::hswish: map(input, output, [](float x) { return x * relu6(x + 3.0f) / 6.0f; }); return;
    case Activation::hsigmoid: map(input, output, [](float x) { return relu6(x + 3.0f) / 6.0f; }); return;
  }
}

void activation_backward(Activation kind, const Tensor& input, const Tensor& grad_output, Tensor& grad_input) {
  if (grad_output.shape() != input.shape()) {
    throw std::invalid_argument("activation backward: gradient " + shape_string(grad_output.shape()) +
                                " for input " + shape_string(input.shape()));
  }
  if (&grad_input != &grad_output && grad_input.shape() != input.shape()) grad_input = Tensor(input.shape());
  const float* x = input.data();
  const float* g = grad_output.data();
  float* d = grad_input.data();
  for_blocks(input.numel(), [&](std::int64_t first, std::int64_t last) {
    switch (kind) {
      // The same values as the per-element conditionals, selected without branches (pick).
      case Activation::relu:
        for (std::int64_t i = first; i < last; ++i) d[i] = pick(x[i] > 0.0f, g[i], 0.0f);
        return;
      case Activation::relu6:
        for (std::int64_t i = first; i < last; ++i) d[i] = pick((x[i] > 0.0f) & (x[i] < 6.0f), g[i], 0.0f);
        return;
      case Activation::hswish:
        for (std::int64_t i = first; i < last; ++i) {
          const float v = x[i], ramp = (2.0f * v + 3.0f) / 6.0f;
          d[i] = g[i] * pick(v <= -3.0f, 0.0f, pick(v >= 3.0f, 1.0f, ramp));
        }
        return;
      case Activation::hsigmoid:
        for (std::int64_t i = first; i < last; ++i) d[i] = pick((x[i] > -3.0f) & (x[i] < 3.0f), g[i] / 6.0f, 0.0f);
        return;
    }
  });
}

}  // namespace mite::nn
