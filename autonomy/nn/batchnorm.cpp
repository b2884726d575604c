#include "autonomy/nn/batchnorm.hpp"

#include <cmath>

#include <algorithm>
#include <stdexcept>

#include "autonomy/nn/parallel.hpp"
#include "autonomy/nn/scratch.hpp"
#include "autonomy/nn/small_copy.hpp"

namespace mite::nn {
namespace {

struct Layout {
  std::int64_t batch, channels, plane;
};

// Reductions keep eight interleaved partial sums (element i of a run goes to lane i % 8), then add
// the lanes in order: a fixed order, which the compiler is free to vectorise.
constexpr int kLanes = 8;
struct LaneSum {
  double lane[kLanes] = {};
  template <typename F>
  void add(std::int64_t n, F value) {
    std::int64_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
      for (int j = 0; j < kLanes; ++j) lane[j] += value(i + j);
    for (int j = 0; i < n; ++i, ++j) lane[j] += value(i);
  }
  double total() const {
    double t = 0.0;
    for (double v : lane) t += v;
    return t;
  }
};

// Channel c's values of every image, copied into one run (`out`, batch * plane values), so the
// training statistics are lane sums over a single run however small the maps are (a 2x2 map
// alone is shorter than the lanes).
void gather_channel(const float* data, const Layout& l, std::int64_t c, float* out) {
  for (std::int64_t b = 0; b < l.batch; ++b) copy_floats(data + (b * l.channels + c) * l.plane, l.plane, out + b * l.plane);
}

// The inverse: a run back into channel c of every image. Element-wise passes run over the runs
// (one long loop instead of a 4-value loop per image) and are scattered once.
void scatter_channel(const float* run, const Layout& l, std::int64_t c, float* data) {
  for (std::int64_t b = 0; b < l.batch; ++b) copy_floats(run + b * l.plane, l.plane, data + (b * l.channels + c) * l.plane);
}

// Runs body(c) for every channel, a block of neighbouring channels per work item. On small maps
// one channel of one image is a few floats (16 bytes on 2x2), so threads given single channels
// would keep writing the same cache lines; blocks of at least 64 values per image keep them apart.
// Channels are independent, so the blocking changes no value.
template <typename Body>
void for_channel_blocks(const Layout& l, Body body) {
  const std::int64_t per_block = l.plane >= 64 ? 1 : (64 + l.plane - 1) / std::max<std::int64_t>(1, l.plane);
  parallel_for((l.channels + per_block - 1) / per_block, [&](std::int64_t block) {
    for (std::int64_t c = block * per_block; c < std::min(l.channels, (block + 1) * per_block); ++c) body(c);
  });
}

Layout layout_of(const Tensor& input, const Tensor& gamma) {
  if (input.rank() < 2 || input.dim(1) != gamma.numel()) {
    throw std::invalid_argument("batchnorm over " + std::to_string(gamma.numel()) + " channels given " +
                                shape_string(input.shape()));
  }
  const std::int64_t batch = input.dim(0), channels = input.dim(1);
  return {batch, channels, batch * channels == 0 ? 0 : input.numel() / (batch * channels)};
}

}  // namespace

void batchnorm_forward_train(const Tensor& input, const Tensor& gamma, const Tensor& beta, Tensor& running_mean,
                             Tensor& running_var, const BatchNormParams& params, Tensor& output,
                             BatchNormCache& cache) {
  const Layout l = layout_of(input, gamma);
  const std::int64_t count = l.batch * l.plane;
  if (count < 2) throw std::invalid_argument("batchnorm training needs more than one value per channel");
  if (output.shape() != input.shape()) output = Tensor(input.shape());
  if (cache.normalised.shape() != input.shape()) cache.normalised = Tensor(input.shape());
  cache.inv_std.assign(static_cast<std::size_t>(l.channels), 0.0f);
  // Channels are independent and each is reduced in index order by one thread.
  for_channel_blocks(l, [&](std::int64_t c) {
    // Statistics in double, in a fixed order: exact enough and the same on every run.
    thread_local ScratchBuffer run_buffer, xh_buffer, y_buffer;
    float* run = run_buffer.get(count);
    float* __restrict xh = xh_buffer.get(count);
    float* __restrict y = y_buffer.get(count);
    gather_channel(input.data(), l, c, run);
    LaneSum sums, square_sums;
    sums.add(count, [run](std::int64_t i) { return static_cast<double>(run[i]); });
    const double mean = sums.total() / static_cast<double>(count);
    square_sums.add(count, [run, mean](std::int64_t i) { return (run[i] - mean) * (run[i] - mean); });
    const double squares = square_sums.total();
    const double var = squares / static_cast<double>(count);
    const float inv_std = static_cast<float>(1.0 / std::sqrt(var + params.eps));
    cache.inv_std[static_cast<std::size_t>(c)] = inv_std;
    const float g = gamma[c], bt = beta[c], m = static_cast<float>(mean);
    for (std::int64_t i = 0; i < count; ++i) {
      xh[i] = (run[i] - m) * inv_std;
      y[i] = xh[i] * g + bt;
    }
    scatter_channel(xh, l, c, cache.normalised.data());
    scatter_channel(y, l, c, output.data());
    const double unbiased = squares / static_cast<double>(count - 1);
    running_mean[c] = static_cast<float>((1.0 - params.momentum) * running_mean[c] + params.momentum * mean);
    running_var[c] = static_cast<float>((1.0 - params.momentum) * running_var[c] + params.momentum * unbiased);
  });
}

void batchnorm_affine(const Tensor& gamma, const Tensor& beta, const Tensor& running_mean,
                      const Tensor& running_var, const BatchNormParams& params, std::vector<float>& scale,
                      std::vector<float>& shift) {
  const std::int64_t channels = gamma.numel();
  scale.resize(static_cast<std::size_t>(channels));
  shift.resize(static_cast<std::size_t>(channels));
  for (std::int64_t c = 0; c < channels; ++c) {
    const double s = gamma[c] / std::sqrt(static_cast<double>(running_var[c]) + params.eps);
    scale[static_cast<std::size_t>(c)] = static_cast<float>(s);
    shift[static_cast<std::size_t>(c)] = static_cast<float>(beta[c] - running_mean[c] * s);
  }
}

void batchnorm_forward_eval(const Tensor& input, const Tensor& gamma, const Tensor& beta,
                            const Tensor& running_mean, const Tensor& running_var, const BatchNormParams& params,
                            Tensor& output) {
  const Layout l = layout_of(input, gamma);
  if (output.shape() != input.shape()) output = Tensor(input.shape());
  std::vector<float> scale, shift;
  batchnorm_affine(gamma, beta, running_mean, running_var, params, scale, shift);
  for_channel_blocks(l, [&](std::int64_t c) {
    for (std::int64_t b = 0; b < l.batch; ++b) {
      const std::int64_t offset = (b * l.channels + c) * l.plane;
      const float s = scale[static_cast<std::size_t>(c)], t = shift[static_cast<std::size_t>(c)];
      const float* x = input.data() + offset;
      float* y = output.data() + offset;
      for (std::int64_t i = 0; i < l.plane; ++i) y[i] = x[i] * s + t;
    }
  });
}

void batchnorm_backward_train(const Tensor& grad_output, const Tensor& gamma, const BatchNormCache& cache,
                              Tensor& grad_input, Tensor& grad_gamma, Tensor& grad_beta) {
  const Layout l = layout_of(grad_output, gamma);
  if (cache.normalised.shape() != grad_output.shape()) {
    throw std::invalid_argument("batchnorm backward without a matching training forward");
  }
  if (grad_input.shape() != grad_output.shape()) grad_input = Tensor(grad_output.shape());
  const double count = static_cast<double>(l.batch * l.plane);
  const std::int64_t n = l.batch * l.plane;
  for_channel_blocks(l, [&](std::int64_t c) {
    thread_local ScratchBuffer g_buffer, xh_buffer, d_buffer;
    float* g_run = g_buffer.get(n);
    float* xh_run = xh_buffer.get(n);
    float* __restrict d = d_buffer.get(n);
    gather_channel(grad_output.data(), l, c, g_run);
    gather_channel(cache.normalised.data(), l, c, xh_run);
    LaneSum g_sums, gx_sums;
    g_sums.add(n, [g_run](std::int64_t i) { return static_cast<double>(g_run[i]); });
    gx_sums.add(n, [g_run, xh_run](std::int64_t i) { return static_cast<double>(g_run[i]) * xh_run[i]; });
    const double sum_g = g_sums.total(), sum_gx = gx_sums.total();
    grad_gamma[c] += static_cast<float>(sum_gx);
    grad_beta[c] += static_cast<float>(sum_g);
    const float k = gamma[c] * cache.inv_std[static_cast<std::size_t>(c)];
    const float mean_g = static_cast<float>(sum_g / count), mean_gx = static_cast<float>(sum_gx / count);
    for (std::int64_t i = 0; i < n; ++i) d[i] = k * (g_run[i] - mean_g - xh_run[i] * mean_gx);
    scatter_channel(d, l, c, grad_input.data());
  });
}

void batchnorm_backward_eval(const Tensor& input, const Tensor& grad_output, const Tensor& gamma,
                             const Tensor& running_mean, const Tensor& running_var, const BatchNormParams& params,
                             Tensor& grad_input, Tensor& grad_gamma, Tensor& grad_beta) {
  const Layout l = layout_of(input, gamma);
  if (grad_input.shape() != input.shape()) grad_input = Tensor(input.shape());
  for_channel_blocks(l, [&](std::int64_t c) {
    const float inv_std = static_cast<float>(1.0 / std::sqrt(static_cast<double>(running_var[c]) + params.eps));
    const float m = running_mean[c], k = gamma[c] * inv_std;
    double sum_g = 0.0, sum_gx = 0.0;
    for (std::int64_t b = 0; b < l.batch; ++b) {
      const std::int64_t offset = (b * l.channels + c) * l.plane;
      const float* x = input.data() + offset;
      const float* g = grad_output.data() + offset;
      float* d = grad_input.data() + offset;
      for (std::int64_t i = 0; i < l.plane; ++i) {
        sum_g += g[i];
        sum_gx += static_cast<double>(g[i]) * ((x[i] - m) * inv_std);
        d[i] = g[i] * k;
      }
    }
    grad_gamma[c] += static_cast<float>(sum_gx);
    grad_beta[c] += static_cast<float>(sum_g);
  });
}

}  // namespace mite::nn
