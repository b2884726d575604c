#include "autonomy/nn/depthwise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "autonomy/nn/parallel.hpp"
#include "autonomy/nn/scratch.hpp"

namespace mite::nn {
namespace {

// Images per partial weight-gradient sum (fixed: part of the result).
constexpr std::int64_t kChunk = 8;

struct Geometry {
  std::int64_t batch, channels, h, w, ho, wo, k, stride, pad, taps;
};

Geometry geometry_of(const Tensor& input, const Conv2dParams& p) {
  const Shape out = conv2d_output_shape(input.shape(), p);
  Geometry g{};
  g.batch = input.dim(0);
  g.channels = input.dim(1);
  g.h = input.dim(2);
  g.w = input.dim(3);
  g.ho = out[2];
  g.wo = out[3];
  g.k = p.kernel;
  g.stride = p.stride;
  g.pad = p.padding;
  g.taps = g.k * g.k;
  return g;
}

// weight [c][tap] -> [tap][c].
std::vector<float> taps_major(const Tensor& weight, const Geometry& g) {
  std::vector<float> t(static_cast<std::size_t>(g.taps * g.channels));
  for (std::int64_t c = 0; c < g.channels; ++c)
    for (std::int64_t i = 0; i < g.taps; ++i) t[static_cast<std::size_t>(i * g.channels + c)] = weight[c * g.taps + i];
  return t;
}

// Image [c][y][x] -> [y][x][c].
void to_channels_last(const float* image, const Geometry& g, float* out) {
  const std::int64_t plane = g.h * g.w;
  for (std::int64_t c = 0; c < g.channels; ++c)
    for (std::int64_t i = 0; i < plane; ++i) out[i * g.channels + c] = image[c * plane + i];
}

// The taps of output row/column o that land inside the image (not on the zero padding):
// [first, last).
void inside_taps(std::int64_t o, std::int64_t extent, const Geometry& g, std::int64_t& first, std::int64_t& last) {
  const std::int64_t origin = o * g.stride - g.pad;  // input index of tap 0
  first = std::max<std::int64_t>(0, -origin);
  last = std::min(g.k, extent - origin);
}

bool all_finite(const std::vector<float>& values) {
  for (float v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

void depthwise_forward(const Tensor& input, const Tensor& weight, const Conv2dParams& p, Tensor& output) {
  const Geometry g = geometry_of(input, p);
  const Shape out_shape{g.batch, g.channels, g.ho, g.wo};
  if (output.shape() != out_shape) output = Tensor(out_shape);
  const std::vector<float> wt = taps_major(weight, g);
  const std::int64_t C = g.channels;
  // A tap on the padding adds w * 0 = +-0, which leaves a sum that started at +0 unchanged, so
  // such taps are skipped. Only a non-finite weight would make that product matter (NaN); then
  // every tap runs, on explicit zeros, exactly as the definition reads.
  const bool skip_padding = all_finite(wt);
  const std::vector<float> zeros(static_cast<std::size_t>(C), 0.0f);
  parallel_for(g.batch, [&](std::int64_t b) {
    thread_local ScratchBuffer image_buffer, acc_buffer;
    float* image = image_buffer.get(g.h * g.w * C);
    float* __restrict acc = acc_buffer.get(C);
    to_channels_last(input.data() + b * C * g.h * g.w, g, image);
    float* out = output.data() + b * C * g.ho * g.wo;
    for (std::int64_t oy = 0; oy < g.ho; ++oy) {
      std::int64_t ky0, ky1;
      inside_taps(oy, g.h, g, ky0, ky1);
      for (std::int64_t ox = 0; ox < g.wo; ++ox) {
        std::int64_t kx0, kx1;
        inside_taps(ox, g.w, g, kx0, kx1);
        std::fill(acc, acc + C, 0.0f);
        for (std::int64_t ky = 0; ky < g.k; ++ky) {
          for (std::int64_t kx = 0; kx < g.k; ++kx) {
            const bool inside = ky >= ky0 && ky < ky1 && kx >= kx0 && kx < kx1;
            if (!inside && skip_padding) continue;
            const float* __restrict src =
                inside ? image + ((oy * g.stride + ky - g.pad) * g.w + ox * g.stride + kx - g.pad) * C : zeros.data();
            const float* __restrict wk = wt.data() + (ky * g.k + kx) * C;
            for (std::int64_t c = 0; c < C; ++c) acc[c] += wk[c] * src[c];
          }
        }
        const std::int64_t pixel = oy * g.wo + ox;
        for (std::int64_t c = 0; c < C; ++c) out[c * g.ho * g.wo + pixel] = acc[c];
      }
    }
  });
}

void depthwise_backward(const Tensor& input, const Tensor& weight, const Tensor& grad_output,
                        const Conv2dParams& p, Tensor* grad_input, Tensor& grad_weight, Tensor* grad_bias) {
  const Geometry g = geometry_of(input, p);
  if (grad_weight.shape() != weight.shape()) grad_weight = Tensor(weight.shape());
  if (grad_input && grad_input->shape() != input.shape()) *grad_input = Tensor(input.shape());
  if (grad_bias && grad_bias->numel() != g.channels) *grad_bias = Tensor({g.channels});
  const std::vector<float> wt = taps_major(weight, g);
  const std::int64_t C = g.channels, plane_in = g.h * g.w, plane_out = g.ho * g.wo;
  const std::int64_t chunks = (g.batch + kChunk - 1) / kChunk;
  // Per chunk: weight-gradient sums [tap][c], then bias sums [c].
  std::vector<float> parts(static_cast<std::size_t>(chunks * (g.taps + 1) * C), 0.0f);
  parallel_for(chunks, [&](std::int64_t chunk) {
    thread_local ScratchBuffer image_buffer, grad_image_buffer, pixel_buffer;
    float* image = image_buffer.get(plane_in * C);
    float* grad_image = grad_image_buffer.get(plane_in * C);
    float* __restrict gc = pixel_buffer.get(C);  // the output gradient at one pixel, channels-last
    float* __restrict gw = parts.data() + chunk * (g.taps + 1) * C;
    float* __restrict gb = gw + g.taps * C;
    for (std::int64_t b = chunk * kChunk; b < std::min(g.batch, (chunk + 1) * kChunk); ++b) {
      to_channels_last(input.data() + b * C * plane_in, g, image);
      std::fill(grad_image, grad_image + plane_in * C, 0.0f);
      const float* g_out = grad_output.data() + b * C * plane_out;
      // Taps on the zero padding contribute nothing to either gradient and are skipped.
      for (std::int64_t oy = 0; oy < g.ho; ++oy) {
        std::int64_t ky0, ky1;
        inside_taps(oy, g.h, g, ky0, ky1);
        for (std::int64_t ox = 0; ox < g.wo; ++ox) {
          std::int64_t kx0, kx1;
          inside_taps(ox, g.w, g, kx0, kx1);
          const std::int64_t pixel = oy * g.wo + ox;
          for (std::int64_t c = 0; c < C; ++c) gc[c] = g_out[c * plane_out + pixel];
          for (std::int64_t c = 0; c < C; ++c) gb[c] += gc[c];
          for (std::int64_t ky = ky0; ky < ky1; ++ky) {
            for (std::int64_t kx = kx0; kx < kx1; ++kx) {
              const std::int64_t offset = ((oy * g.stride + ky - g.pad) * g.w + ox * g.stride + kx - g.pad) * C;
              const float* __restrict src = image + offset;
              float* __restrict dst = grad_image + offset;
              const float* __restrict wk = wt.data() + (ky * g.k + kx) * C;
              float* __restrict gk = gw + (ky * g.k + kx) * C;
              for (std::int64_t c = 0; c < C; ++c) {
                dst[c] += wk[c] * gc[c];
                gk[c] += gc[c] * src[c];
              }
            }
          }
        }
      }
      if (grad_input) {
        float* out = grad_input->data() + b * C * plane_in;
        for (std::int64_t c = 0; c < C; ++c)
          for (std::int64_t i = 0; i < plane_in; ++i) out[c * plane_in + i] = grad_image[i * C + c];
      }
    }
  });
  for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
    const float* gw = parts.data() + chunk * (g.taps + 1) * C;
    for (std::int64_t c = 0; c < C; ++c)
      for (std::int64_t t = 0; t < g.taps; ++t) grad_weight[c * g.taps + t] += gw[t * C + c];
    if (grad_bias)
      for (std::int64_t c = 0; c < C; ++c) (*grad_bias)[c] += gw[g.taps * C + c];
  }
}

}  // namespace mite::nn
