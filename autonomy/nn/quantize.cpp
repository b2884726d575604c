#include "autonomy/nn/quantize.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mite::nn {
namespace {

using FloatMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IntMatrix = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Integer products on the float GEMM: every |(q - zero_point) * w_q| <= 255 * 127, so a sum of
// up to 512 of them stays below 2^24 and every float partial sum is an exact integer, whatever
// order the GEMM adds in. Longer sums are cut into 512-term chunks added in int32.
constexpr std::int64_t exact_chunk = 512;

// acc (m x n, int32) = a (m x k, row stride k) * b (k x n), all values small integers.
void integer_product(const float* a, const float* b, std::int64_t m, std::int64_t n, std::int64_t k, IntMatrix& acc) {
  using Strided = Eigen::Map<const FloatMatrix, 0, Eigen::OuterStride<>>;
  acc.setZero(m, n);
  FloatMatrix partial(m, n);
  for (std::int64_t k0 = 0; k0 < k; k0 += exact_chunk) {
    const std::int64_t kc = std::min(exact_chunk, k - k0);
    partial.noalias() = Strided(a + k0, m, kc, Eigen::OuterStride<>(k)) *
                        Eigen::Map<const FloatMatrix>(b + k0 * n, kc, n);
    acc += partial.cast<std::int32_t>();
  }
}

// Round half away from zero, after clamping so the float addition is exact (|v| < 2^23).
inline std::int32_t round_to_int(float v) { return static_cast<std::int32_t>(v + (v >= 0.0f ? 0.5f : -0.5f)); }

std::int32_t quantize_value(float x, const QuantParams& q) {
  const float bound_lo = -128.0f - static_cast<float>(q.zero_point), bound_hi = 127.0f - static_cast<float>(q.zero_point);
  const float scaled = std::min(bound_hi, std::max(bound_lo, x / q.scale));
  return std::min(127, std::max(-128, round_to_int(scaled) + q.zero_point));
}

// Input as (q - zero_point), integers in [-255, 255] held in floats; 0 where the input was 0.
std::vector<float> shifted_input(const Tensor& input, const QuantParams& q) {
  std::vector<float> out(static_cast<std::size_t>(input.numel()));
  for (std::int64_t i = 0; i < input.numel(); ++i) {
    out[static_cast<std::size_t>(i)] = static_cast<float>(quantize_value(input[i], q) - q.zero_point);
  }
  return out;
}

std::vector<float> widen(const std::vector<std::int8_t>& values) { return {values.begin(), values.end()}; }

[[noreturn]] void inference_only(const std::string& kind) {
  throw std::logic_error(kind + " is inference only: train the float model and quantise again");
}

void add_int8_counts(LayerCount& c, const Shape& input, std::int64_t macs, bool bias) {
  c.macs = macs;
  c.mac_precision = sim::Precision::int8;
  c.paper_macs = macs + (bias ? shape_numel(c.output_shape) : 0);
  c.elementwise["quantize"] = shape_numel(input);
  c.elementwise["dequantize"] = shape_numel(c.output_shape);
  if (bias) c.elementwise["bias_add"] = shape_numel(c.output_shape);
}

// Records the range of what flows into a conv or linear layer during calibration.
class RangeObserver : public Layer {
 public:
  explicit RangeObserver(LayerPtr inner) : inner_(std::move(inner)) {}
  std::string kind() const override { return inner_->kind(); }
  Shape output_shape(const Shape& input) const override { return inner_->output_shape(input); }
  Tensor forward(Tensor input, Mode mode) override {
    for (std::int64_t i = 0; i < input.numel(); ++i) {
      min_ = std::min(min_, input[i]);
      max_ = std::max(max_, input[i]);
    }
    return inner_->forward(std::move(input), mode);
  }
  Tensor backward(const Tensor&) override { inference_only("calibration"); }
  void count(const Shape& input, const std::string& name, CountContext& context) const override {
    inner_->count(input, name, context);
  }
  LayerPtr quantised() const {
    if (min_ > max_) throw std::invalid_argument("int8 calibration never reached a " + inner_->kind() + " layer");
    const QuantParams q = choose_activation_quant(min_, max_);
    if (const auto* conv = dynamic_cast<const Conv2d*>(inner_.get())) return std::make_unique<Int8Conv2d>(*conv, q);
    return std::make_unique<Int8Linear>(dynamic_cast<const Linear&>(*inner_), q);
  }

 private:
  LayerPtr inner_;
  float min_ = std::numeric_limits<float>::infinity();
  float max_ = -std::numeric_limits<float>::infinity();
};

}  // namespace

std::int32_t quantize_activation(float x, const QuantParams& q) { return quantize_value(x, q); }

QuantParams choose_activation_quant(float min, float max) {
  min = std::min(min, 0.0f);
  max = std::max(max, 0.0f);
  QuantParams q;
  q.scale = max > min ? (max - min) / 255.0f : 1.0f;
  q.zero_point = static_cast<std::int32_t>(std::min(127.0f, std::max(-128.0f, std::round(-128.0f - min / q.scale))));
  return q;
}

Int8Weights quantize_weights_per_channel(const Tensor& weight) {
  Int8Weights w;
  const std::int64_t channels = weight.dim(0), per_channel = weight.numel() / channels;
  w.values.resize(static_cast<std::size_t>(weight.numel()));
  for (std::int64_t c = 0; c < channels; ++c) {
    float peak = 0.0f;
    for (std::int64_t i = 0; i < per_channel; ++i) peak = std::max(peak, std::abs(weight[c * per_channel + i]));
    const float scale = peak > 0.0f ? peak / 127.0f : 1.0f;
    w.scales.push_back(scale);
    for (std::int64_t i = 0; i < per_channel; ++i) {
      const float q = std::round(weight[c * per_channel + i] / scale);
      w.values[static_cast<std::size_t>(c * per_channel + i)] = static_cast<std::int8_t>(std::min(127.0f, std::max(-127.0f, q)));
    }
  }
  return w;
}

Int8Conv2d::Int8Conv2d(const Conv2d& conv, QuantParams input)
    : params_(conv.params()), weights_(quantize_weights_per_channel(conv.weight)), input_(input) {
  weights_wide_ = widen(weights_.values);
  if (conv.has_bias()) bias_ = conv.bias;
}

Tensor Int8Conv2d::forward(Tensor input, Mode mode) {
  if (mode == Mode::train) inference_only(kind());
  const Shape out_shape = conv2d_output_shape(input.shape(), params_);
  Tensor output(out_shape);
  const std::vector<float> x = shifted_input(input, input_);
  const std::int64_t n = out_shape[0], h = input.dim(2), w = input.dim(3), ho = out_shape[2], wo = out_shape[3];
  const std::int64_t k = params_.kernel, cin_g = params_.in_channels / params_.groups;
  const std::int64_t cout_g = params_.out_channels / params_.groups, kdim = cin_g * k * k;
  const bool depthwise = is_depthwise(params_);
  const bool pointwise = k == 1 && params_.stride == 1 && params_.padding == 0;
  const std::int64_t pw = w + 2 * params_.padding, ph = h + 2 * params_.padding;
  std::vector<float> col(static_cast<std::size_t>(depthwise ? ph * pw : (pointwise ? 1 : kdim * ho * wo)));
  IntMatrix acc(cout_g, ho * wo);
  for (std::int64_t b = 0; b < n; ++b) {
    for (std::int64_t g = 0; g < params_.groups; ++g) {
      const float* source = x.data() + (b * params_.in_channels + g * cin_g) * h * w;
      if (depthwise) {
        // Zero-padded integer plane, taps summed per output.
        std::fill(col.begin(), col.end(), 0.0f);
        for (std::int64_t y = 0; y < h; ++y)
          std::copy(source + y * w, source + (y + 1) * w, col.begin() + (y + params_.padding) * pw + params_.padding);
        const float* taps = weights_wide_.data() + g * k * k;
        if (k * k > exact_chunk) throw std::invalid_argument("int8 depthwise kernel too large for exact sums");
        for (std::int64_t oy = 0; oy < ho; ++oy)
          for (std::int64_t ox = 0; ox < wo; ++ox) {
            const float* base = col.data() + oy * params_.stride * pw + ox * params_.stride;
            float sum = 0.0f;
            for (std::int64_t ky = 0; ky < k; ++ky)
              for (std::int64_t kx = 0; kx < k; ++kx) sum += taps[ky * k + kx] * base[ky * pw + kx];
            acc(0, oy * wo + ox) = static_cast<std::int32_t>(sum);
          }
      } else {
        if (!pointwise) {
          // im2col of the shifted integers; out-of-image taps are 0, as zero padding in float.
          std::fill(col.begin(), col.end(), 0.0f);
          for (std::int64_t c = 0; c < cin_g; ++c)
            for (std::int64_t ky = 0; ky < k; ++ky)
              for (std::int64_t kx = 0; kx < k; ++kx)
                for (std::int64_t oy = 0; oy < ho; ++oy) {
                  const std::int64_t iy = oy * params_.stride - params_.padding + ky;
                  if (iy < 0 || iy >= h) continue;
                  for (std::int64_t ox = 0; ox < wo; ++ox) {
                    const std::int64_t ix = ox * params_.stride - params_.padding + kx;
                    if (ix < 0 || ix >= w) continue;
                    col[static_cast<std::size_t>(((c * k + ky) * k + kx) * ho * wo + oy * wo + ox)] =
                        source[(c * h + iy) * w + ix];
                  }
                }
          source = col.data();
        }
        integer_product(weights_wide_.data() + g * cout_g * kdim, source, cout_g, ho * wo, kdim, acc);
      }
      for (std::int64_t o = 0; o < cout_g; ++o) {
        const std::int64_t channel = g * cout_g + o;
        const float scale = input_.scale * weights_.scales[static_cast<std::size_t>(channel)];
        const float shift = bias_.empty() ? 0.0f : bias_[channel];
        float* y = output.data() + (b * params_.out_channels + channel) * ho * wo;
        for (std::int64_t i = 0; i < ho * wo; ++i) y[i] = static_cast<float>(acc(o, i)) * scale + shift;
      }
    }
  }
  return output;
}

Tensor Int8Conv2d::backward(const Tensor&) { inference_only(kind()); }

void Int8Conv2d::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c;
  c.name = name;
  c.kind = kind();
  c.input_shape = input;
  c.output_shape = output_shape(input);
  add_int8_counts(c, input,
                  shape_numel(c.output_shape) * (params_.in_channels / params_.groups) * params_.kernel * params_.kernel,
                  !bias_.empty());
  c.parameters = static_cast<std::int64_t>(weights_.values.size()) + bias_.numel();
  context.add(std::move(c));
}

Int8Linear::Int8Linear(const Linear& linear, QuantParams input)
    : in_(linear.in_features()), out_(linear.out_features()), weights_(quantize_weights_per_channel(linear.weight)),
      input_(input) {
  weights_wide_ = widen(weights_.values);
  if (linear.has_bias()) bias_ = linear.bias;
}

Shape Int8Linear::output_shape(const Shape& input) const {
  if (input.empty() || input[0] <= 0 || shape_numel(input) != input[0] * in_) {
    throw std::invalid_argument("linear with " + std::to_string(in_) + " inputs given " + shape_string(input));
  }
  return {input[0], out_};
}

Tensor Int8Linear::forward(Tensor input, Mode mode) {
  if (mode == Mode::train) inference_only(kind());
  const Shape out_shape = output_shape(input.shape());
  const std::vector<float> x = shifted_input(input, input_);
  // acc^T (out x n) = W (out x in) * x^T (in x n).
  const FloatMatrix xt = Eigen::Map<const FloatMatrix>(x.data(), out_shape[0], in_).transpose();
  IntMatrix acc_t;
  integer_product(weights_wide_.data(), xt.data(), out_, out_shape[0], in_, acc_t);
  const IntMatrix acc = acc_t.transpose();
  Tensor output(out_shape);
  for (std::int64_t b = 0; b < out_shape[0]; ++b)
    for (std::int64_t o = 0; o < out_; ++o)
      output[b * out_ + o] = static_cast<float>(acc(b, o)) * (input_.scale * weights_.scales[static_cast<std::size_t>(o)]) +
                             (bias_.empty() ? 0.0f : bias_[o]);
  return output;
}

Tensor Int8Linear::backward(const Tensor&) { inference_only(kind()); }

void Int8Linear::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c;
  c.name = name;
  c.kind = kind();
  c.input_shape = input;
  c.output_shape = output_shape(input);
  add_int8_counts(c, input, shape_numel(c.output_shape) * in_, !bias_.empty());
  c.paper_macs = shape_numel(c.output_shape) * (2 * in_ - 1 + (bias_.empty() ? 0 : 1));
  c.parameters = static_cast<std::int64_t>(weights_.values.size()) + bias_.numel();
  context.add(std::move(c));
}

void quantize_int8(Layer& model, const std::vector<Tensor>& calibration) {
  if (calibration.empty()) throw std::invalid_argument("int8 quantisation needs at least one calibration batch");
  model.fold_batchnorm();
  model.replace_layers([](LayerPtr layer) -> LayerPtr {
    if (dynamic_cast<Conv2d*>(layer.get()) || dynamic_cast<Linear*>(layer.get())) {
      return std::make_unique<RangeObserver>(std::move(layer));
    }
    return layer;
  });
  for (const Tensor& batch : calibration) model.forward(batch, Mode::inference);
  model.replace_layers([](LayerPtr layer) -> LayerPtr {
    if (auto* observer = dynamic_cast<RangeObserver*>(layer.get())) return observer->quantised();
    return layer;
  });
}

}  // namespace mite::nn
