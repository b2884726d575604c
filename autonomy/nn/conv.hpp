#pragma once
// 2-D convolution over NCHW float tensors: im2col + GEMM in general, depthwise (groups ==
// channels) convolutions channels-last (depthwise.hpp), training-batch 1x1 convolutions as
// products over pieces of the batch (pointwise.hpp), and the matching backward passes.
#include <cstdint>

#include "autonomy/nn/tensor.hpp"

namespace mite::nn {

struct Conv2dParams {
  std::int64_t in_channels = 0;
  std::int64_t out_channels = 0;
  std::int64_t kernel = 1;   // square kernel
  std::int64_t stride = 1;
  std::int64_t padding = 0;  // zeros on every side
  std::int64_t groups = 1;
};

// Throws when the parameters are inconsistent (channels not divisible by groups, ...).
void validate(const Conv2dParams& params);
// [n, out, ho, wo] for an input [n, in, h, w]; throws on a wrong channel count or empty output.
Shape conv2d_output_shape(const Shape& input, const Conv2dParams& params);
// Weight shape [out, in / groups, k, k].
Shape conv2d_weight_shape(const Conv2dParams& params);
bool is_depthwise(const Conv2dParams& params);

// output = conv(input, weight) (+ bias[c] when bias is non-null). `output` is resized.
// `whole_batch` (training) lets 1x1 convolutions run as products over pieces of the batch
// (pointwise.hpp): faster, but summed in a different blocking, so inference leaves it off and
// keeps the per-image products its results were recorded with.
void conv2d_forward(const Tensor& input, const Tensor& weight, const Tensor* bias,
                    const Conv2dParams& params, Tensor& output, bool whole_batch = false);

// Adds d(loss)/d(weight) into grad_weight and d(loss)/d(bias) into grad_bias (when non-null);
// writes d(loss)/d(input) into grad_input (when non-null; resized).
void conv2d_backward(const Tensor& input, const Tensor& weight, const Tensor& grad_output,
                     const Conv2dParams& params, Tensor* grad_input, Tensor& grad_weight,
                     Tensor* grad_bias);

}  // namespace mite::nn
