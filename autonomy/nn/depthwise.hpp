#pragma once
// Depthwise convolution (groups == channels == outputs) of a whole batch, computed channels-last:
// each image is transposed to [pixel][channel], so the work at one output pixel and tap is a run
// over all channels, which vectorises however small the map is, and taps that fall on the zero
// padding are skipped (MicroBotNet convolves 2x2 and 4x4 maps with 5x5 kernels, where most taps
// do). The arithmetic per value is the plain definition: an output sums its taps in (ky, kx) order
// from 0 (bit for bit what a per-output loop over the padded image gives); a weight gradient sums
// over images in fixed chunks and pixels in row order, chunks added in order; an input gradient
// receives its contributions in (oy, ox, ky, kx) order. Nothing depends on the thread count.
#include "autonomy/nn/conv.hpp"
#include "autonomy/nn/tensor.hpp"

namespace mite::nn {

// output [n, c, ho, wo] (resized); no bias.
void depthwise_forward(const Tensor& input, const Tensor& weight, const Conv2dParams& params, Tensor& output);

// Adds d(loss)/d(weight) into grad_weight and, when non-null, d(loss)/d(bias) into grad_bias;
// writes d(loss)/d(input) into grad_input when non-null (resized).
void depthwise_backward(const Tensor& input, const Tensor& weight, const Tensor& grad_output,
                        const Conv2dParams& params, Tensor* grad_input, Tensor& grad_weight, Tensor* grad_bias);

}  // namespace mite::nn
