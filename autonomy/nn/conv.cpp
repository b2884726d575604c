#include "autonomy/nn/conv.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "autonomy/nn/depthwise.hpp"
#include "autonomy/nn/gemm.hpp"
#include "autonomy/nn/parallel.hpp"
#include "autonomy/nn/pointwise.hpp"

namespace mite::nn {
namespace {

std::int64_t output_extent(std::int64_t in, const Conv2dParams& p) {
  return (in + 2 * p.padding - p.kernel) / p.stride + 1;
}

// Output rows o with 0 <= o*stride - padding + tap < in, clamped to [0, out).
void valid_range(std::int64_t in, std::int64_t out, std::int64_t tap, const Conv2dParams& p,
                 std::int64_t& first, std::int64_t& last) {
  const std::int64_t offset = tap - p.padding;  // input index = o * stride + offset
  first = offset >= 0 ? 0 : (-offset + p.stride - 1) / p.stride;
  const std::int64_t limit = in - 1 - offset;  // o * stride <= limit
  last = limit < 0 ? -1 : std::min(out - 1, limit / p.stride);
}

// Scratch space reused between calls; one per thread so concurrent models never share it.
std::vector<float>& scratch(std::size_t size) {
  thread_local std::vector<float> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer;
}

// Visits every (column entry, input position) pair of the im2col matrix that lies inside the
// image: visit(column_value_index, image_index). Padding entries are skipped.
template <typename Visit>
void for_each_column_entry(std::int64_t channels, std::int64_t h, std::int64_t w, std::int64_t ho,
                           std::int64_t wo, const Conv2dParams& p, Visit visit) {
  const std::int64_t k = p.kernel;
  for (std::int64_t c = 0; c < channels; ++c) {
    for (std::int64_t ky = 0; ky < k; ++ky) {
      std::int64_t y0, y1;
      valid_range(h, ho, ky, p, y0, y1);
      for (std::int64_t kx = 0; kx < k; ++kx) {
        std::int64_t x0, x1;
        valid_range(w, wo, kx, p, x0, x1);
        const std::int64_t row = ((c * k + ky) * k + kx) * ho * wo;
        for (std::int64_t oy = y0; oy <= y1; ++oy) {
          const std::int64_t source = c * h * w + (oy * p.stride - p.padding + ky) * w - p.padding + kx;
          for (std::int64_t ox = x0; ox <= x1; ++ox) visit(row + oy * wo + ox, source + ox * p.stride);
        }
      }
    }
  }
}

void im2col(const float* image, std::int64_t channels, std::int64_t h, std::int64_t w, std::int64_t ho,
            std::int64_t wo, const Conv2dParams& p, float* col) {
  std::fill(col, col + channels * p.kernel * p.kernel * ho * wo, 0.0f);
  for_each_column_entry(channels, h, w, ho, wo, p, [&](std::int64_t ci, std::int64_t ii) { col[ci] = image[ii]; });
}

// Inverse scatter of im2col: adds every column entry back to the input position it came from.
void col2im(const float* col, std::int64_t channels, std::int64_t h, std::int64_t w, std::int64_t ho,
            std::int64_t wo, const Conv2dParams& p, float* image) {
  for_each_column_entry(channels, h, w, ho, wo, p, [&](std::int64_t ci, std::int64_t ii) { image[ii] += col[ci]; });
}

// Images per partial parameter-gradient sum in the backward pass (fixed: part of the result).
constexpr std::int64_t kBackwardChunk = 8;

bool is_pointwise(const Conv2dParams& p) { return p.kernel == 1 && p.stride == 1 && p.padding == 0; }

// bias[c] added to every output of channel c.
void add_bias(const Tensor& bias, Tensor& output) {
  const std::int64_t n = output.dim(0), channels = output.dim(1), plane = output.dim(2) * output.dim(3);
  parallel_for(n, [&](std::int64_t b) {
    for (std::int64_t c = 0; c < channels; ++c) {
      const float value = bias[c];
      float* values = output.data() + (b * channels + c) * plane;
      for (std::int64_t i = 0; i < plane; ++i) values[i] += value;
    }
  });
}

}  // namespace

void validate(const Conv2dParams& p) {
  if (p.in_channels <= 0 || p.out_channels <= 0 || p.kernel <= 0 || p.stride <= 0 || p.padding < 0 ||
      p.groups <= 0 || p.in_channels % p.groups != 0 || p.out_channels % p.groups != 0) {
    throw std::invalid_argument("invalid conv2d parameters: in " + std::to_string(p.in_channels) + ", out " +
                                std::to_string(p.out_channels) + ", kernel " + std::to_string(p.kernel) +
                                ", stride " + std::to_string(p.stride) + ", padding " +
                                std::to_string(p.padding) + ", groups " + std::to_string(p.groups));
  }
}

Shape conv2d_output_shape(const Shape& input, const Conv2dParams& p) {
  validate(p);
  if (input.size() != 4 || input[1] != p.in_channels) {
    throw std::invalid_argument("conv2d expects [n, " + std::to_string(p.in_channels) + ", h, w], got " +
                                shape_string(input));
  }
  const std::int64_t ho = output_extent(input[2], p), wo = output_extent(input[3], p);
  if (ho <= 0 || wo <= 0) throw std::invalid_argument("conv2d input " + shape_string(input) + " too small");
  return {input[0], p.out_channels, ho, wo};
}

Shape conv2d_weight_shape(const Conv2dParams& p) {
  validate(p);
  return {p.out_channels, p.in_channels / p.groups, p.kernel, p.kernel};
}

bool is_depthwise(const Conv2dParams& p) { return p.groups == p.in_channels && p.groups == p.out_channels; }

void conv2d_forward(const Tensor& input, const Tensor& weight, const Tensor* bias, const Conv2dParams& p,
                    Tensor& output, bool whole_batch) {
  const Shape out_shape = conv2d_output_shape(input.shape(), p);
  if (weight.shape() != conv2d_weight_shape(p)) {
    throw std::invalid_argument("conv2d weight " + shape_string(weight.shape()) + ", expected " +
                                shape_string(conv2d_weight_shape(p)));
  }
  if (whole_batch && is_pointwise(p) && p.groups == 1) {
    pointwise_forward_batched(input, weight, bias, output);
    return;
  }
  if (is_depthwise(p)) {
    depthwise_forward(input, weight, p, output);
    if (bias) add_bias(*bias, output);
    return;
  }
  if (output.shape() != out_shape) output = Tensor(out_shape);
  const std::int64_t n = input.dim(0), h = input.dim(2), w = input.dim(3);
  const std::int64_t ho = out_shape[2], wo = out_shape[3];
  const std::int64_t cin_g = p.in_channels / p.groups, cout_g = p.out_channels / p.groups;
  const std::int64_t kdim = cin_g * p.kernel * p.kernel, plane_out = ho * wo;
  const bool pointwise = is_pointwise(p);

  // Images are independent: any split over threads gives the same output.
  parallel_for(n, [&](std::int64_t b) {
    std::vector<float>& col = scratch(static_cast<std::size_t>(pointwise ? 1 : kdim * plane_out));
    const float* image = input.data() + b * p.in_channels * h * w;
    float* out = output.data() + b * p.out_channels * plane_out;
    for (std::int64_t g = 0; g < p.groups; ++g) {
      const float* source = image + g * cin_g * h * w;
      if (!pointwise) {
        im2col(source, cin_g, h, w, ho, wo, p, col.data());
        source = col.data();
      }
      gemm(false, false, cout_g, plane_out, kdim, weight.data() + g * cout_g * kdim, source,
           out + g * cout_g * plane_out, false);
    }
  });
  if (bias) add_bias(*bias, output);
}

void conv2d_backward(const Tensor& input, const Tensor& weight, const Tensor& grad_output,
                     const Conv2dParams& p, Tensor* grad_input, Tensor& grad_weight, Tensor* grad_bias) {
  const Shape out_shape = conv2d_output_shape(input.shape(), p);
  if (grad_output.shape() != out_shape) {
    throw std::invalid_argument("conv2d backward: gradient " + shape_string(grad_output.shape()) +
                                ", expected " + shape_string(out_shape));
  }
  if (is_pointwise(p) && p.groups == 1) {
    pointwise_backward_batched(input, weight, grad_output, grad_input, grad_weight, grad_bias);
    return;
  }
  if (is_depthwise(p)) {
    depthwise_backward(input, weight, grad_output, p, grad_input, grad_weight, grad_bias);
    return;
  }
  if (grad_weight.shape() != weight.shape()) grad_weight = Tensor(weight.shape());
  if (grad_input) *grad_input = Tensor(input.shape());
  const std::int64_t n = input.dim(0), h = input.dim(2), w = input.dim(3);
  const std::int64_t ho = out_shape[2], wo = out_shape[3];
  const std::int64_t cin_g = p.in_channels / p.groups, cout_g = p.out_channels / p.groups;
  const std::int64_t kdim = cin_g * p.kernel * p.kernel, plane_out = ho * wo;
  const bool pointwise = is_pointwise(p);
  const std::size_t col_size = static_cast<std::size_t>(kdim * plane_out);
  if (grad_bias && grad_bias->numel() != p.out_channels) *grad_bias = Tensor({p.out_channels});

  // Parameter gradients are summed per chunk of images, then the chunks in order: the chunking
  // is fixed, so the bits do not depend on the thread count.
  const std::int64_t chunks = (n + kBackwardChunk - 1) / kBackwardChunk;
  std::vector<Tensor> weight_parts(static_cast<std::size_t>(chunks));
  std::vector<std::vector<float>> bias_parts(static_cast<std::size_t>(chunks));
  parallel_for(chunks, [&](std::int64_t chunk) {
    Tensor& gw = weight_parts[static_cast<std::size_t>(chunk)];
    gw = Tensor(weight.shape());
    std::vector<float>& gb = bias_parts[static_cast<std::size_t>(chunk)];
    gb.assign(static_cast<std::size_t>(grad_bias ? p.out_channels : 0), 0.0f);
    std::vector<float> col(pointwise ? 1 : col_size), grad_col(col_size);
    for (std::int64_t b = chunk * kBackwardChunk; b < std::min(n, (chunk + 1) * kBackwardChunk); ++b) {
      const float* image = input.data() + b * p.in_channels * h * w;
      const float* g_out = grad_output.data() + b * p.out_channels * plane_out;
      float* g_in = grad_input ? grad_input->data() + b * p.in_channels * h * w : nullptr;
      for (std::int64_t g = 0; g < p.groups; ++g) {
        const float* source = image + g * cin_g * h * w;
        if (!pointwise) {
          im2col(source, cin_g, h, w, ho, wo, p, col.data());
          source = col.data();
        }
        const float* g_plane = g_out + g * cout_g * plane_out;
        gemm(false, true, cout_g, kdim, plane_out, g_plane, source, gw.data() + g * cout_g * kdim, true);
        if (!g_in) continue;
        float* g_source = g_in + g * cin_g * h * w;
        if (pointwise) {
          gemm(true, false, kdim, plane_out, cout_g, weight.data() + g * cout_g * kdim, g_plane, g_source, false);
        } else {
          gemm(true, false, kdim, plane_out, cout_g, weight.data() + g * cout_g * kdim, g_plane, grad_col.data(),
               false);
          col2im(grad_col.data(), cin_g, h, w, ho, wo, p, g_source);
        }
      }
      for (std::size_t c = 0; c < gb.size(); ++c) {
        const float* plane = g_out + static_cast<std::int64_t>(c) * plane_out;
        float sum = 0.0f;
        for (std::int64_t i = 0; i < plane_out; ++i) sum += plane[i];
        gb[c] += sum;
      }
    }
  });
  for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
    const Tensor& gw = weight_parts[static_cast<std::size_t>(chunk)];
    for (std::int64_t i = 0; i < gw.numel(); ++i) grad_weight[i] += gw[i];
    const std::vector<float>& gb = bias_parts[static_cast<std::size_t>(chunk)];
    for (std::size_t c = 0; c < gb.size(); ++c) (*grad_bias)[static_cast<std::int64_t>(c)] += gb[c];
  }
}

}  // namespace mite::nn
