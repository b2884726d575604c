#pragma once
// 1x1 convolutions (groups 1, stride 1, no padding) over a whole training batch. Per image such a
// convolution is a product whose width is the image's pixel count: 4 or 16 on the small maps of
// MicroBotNet, far too narrow for a GEMM kernel to be efficient. Here images are gathered in fixed
// pieces of at least kPointwisePieceColumns pixels, laid out channel-major ([channel][pixel of the
// piece]), so each piece is one product of a useful width. Pieces depend only on the shapes, and
// parameter-gradient partial sums are combined in piece order: the bits never depend on the
// thread count. The summation blocking differs from the per-image path, which inference keeps.
#include <cstdint>

#include "autonomy/nn/tensor.hpp"

namespace mite::nn {

inline constexpr std::int64_t kPointwisePieceColumns = 64;

// Images per piece for planes of `plane` pixels.
std::int64_t pointwise_piece_images(std::int64_t plane);

// output [n, out, h, w] = weight [out, in] x input [n, in, h, w] (+ bias[c]); `output` is resized.
void pointwise_forward_batched(const Tensor& input, const Tensor& weight, const Tensor* bias, Tensor& output);

// Adds d(loss)/d(weight) into grad_weight and d(loss)/d(bias) into grad_bias (when non-null);
// writes d(loss)/d(input) into grad_input (when non-null; resized).
void pointwise_backward_batched(const Tensor& input, const Tensor& weight, const Tensor& grad_output,
                                Tensor* grad_input, Tensor& grad_weight, Tensor* grad_bias);

}  // namespace mite::nn
