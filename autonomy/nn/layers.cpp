#include "autonomy/nn/layers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "autonomy/nn/gemm.hpp"
#include "autonomy/nn/parallel.hpp"

namespace mite::nn {
namespace {

std::int64_t bytes_of(const Shape& shape) { return shape_numel(shape) * 4; }

LayerCount make_count(const std::string& name, const std::string& kind, const Shape& input, const Shape& output) {
  LayerCount count;
  count.name = name;
  count.kind = kind;
  count.input_shape = input;
  count.output_shape = output;
  return count;
}

// Values per parallel work item of the element-wise loops here: a parallel_for costs tens of
// microseconds on a shared machine, so small tensors stay on one thread (any split gives the
// same values).
constexpr std::int64_t kParallelBlock = 16384;

// y[i] += x[i], in blocks over the worker threads.
void add_into(float* y, const float* x, std::int64_t n) {
  constexpr std::int64_t kBlock = kParallelBlock;
  parallel_for((n + kBlock - 1) / kBlock, [&](std::int64_t block) {
    for (std::int64_t i = block * kBlock; i < std::min(n, (block + 1) * kBlock); ++i) y[i] += x[i];
  });
}

// Calls body(b) for every image b of `n`, in blocks of images holding about kParallelBlock values.
template <typename Body>
void for_image_blocks(std::int64_t n, std::int64_t values_per_image, Body body) {
  const std::int64_t per_block = std::max<std::int64_t>(1, kParallelBlock / std::max<std::int64_t>(1, values_per_image));
  parallel_for((n + per_block - 1) / per_block, [&](std::int64_t block) {
    for (std::int64_t b = block * per_block; b < std::min(n, (block + 1) * per_block); ++b) body(b);
  });
}

[[noreturn]] void no_forward(const std::string& kind) {
  throw std::logic_error(kind + " backward called without a training/eval forward");
}

}  // namespace

void CountContext::add(LayerCount count) {
  const std::int64_t live = count.in_place ? std::max(bytes_of(count.input_shape), bytes_of(count.output_shape))
                                           : bytes_of(count.input_shape) + bytes_of(count.output_shape);
  peak_bytes = std::max(peak_bytes, held_bytes + live);
  layers.push_back(std::move(count));
}

std::string join_name(const std::string& prefix, const std::string& name) {
  if (prefix.empty()) return name;
  if (name.empty()) return prefix;
  return prefix + "." + name;
}

void Layer::collect_state(const std::string&, std::vector<StateEntry>&) {}
void Layer::initialise(sim::RandomStream&) {}
void Layer::seed_streams(std::uint64_t, const std::string&) {}
void Layer::fold_batchnorm() {}
void Layer::replace_layers(const LayerReplacer&) {}

// ---------------------------------------------------------------- Conv2d

Conv2d::Conv2d(const Conv2dParams& params, bool bias) : params_(params), has_bias_(bias) {
  weight = Tensor(conv2d_weight_shape(params));
  weight_grad = Tensor(weight.shape());
  if (bias) {
    this->bias = Tensor({params.out_channels});
    bias_grad = Tensor({params.out_channels});
  }
}

Shape Conv2d::output_shape(const Shape& input) const { return conv2d_output_shape(input, params_); }

Tensor Conv2d::forward(Tensor input, Mode mode) {
  Tensor output;
  conv2d_forward(input, weight, has_bias_ ? &bias : nullptr, params_, output, mode == Mode::train);
  if (mode != Mode::inference) {
    input_ = std::move(input);
  } else {
    input_ = Tensor();
  }
  return output;
}

Tensor Conv2d::backward(const Tensor& grad_output) {
  if (input_.empty()) no_forward(kind());
  Tensor grad_input;
  conv2d_backward(input_, weight, grad_output, params_, &grad_input, weight_grad, has_bias_ ? &bias_grad : nullptr);
  return grad_input;
}

void Conv2d::collect_state(const std::string& prefix, std::vector<StateEntry>& out) {
  out.push_back({join_name(prefix, "weight"), &weight, &weight_grad, nullptr});
  if (has_bias_) out.push_back({join_name(prefix, "bias"), &bias, &bias_grad, nullptr});
}

void Conv2d::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, output_shape(input));
  const std::int64_t outputs = shape_numel(c.output_shape);
  c.macs = outputs * (params_.in_channels / params_.groups) * params_.kernel * params_.kernel;
  c.paper_macs = c.macs + (has_bias_ ? outputs : 0);
  if (has_bias_) c.elementwise["bias_add"] = outputs;
  c.parameters = weight.numel() + (has_bias_ ? bias.numel() : 0);
  context.add(std::move(c));
}

void Conv2d::initialise(sim::RandomStream& random) {
  // Reference code: normal(0, sqrt(2 / (k * k * out_channels))), zero bias.
  const double sigma = std::sqrt(2.0 / static_cast<double>(params_.kernel * params_.kernel * params_.out_channels));
  for (std::int64_t i = 0; i < weight.numel(); ++i) weight[i] = static_cast<float>(random.normal(0.0, sigma));
  if (has_bias_) bias.fill(0.0f);
}

void Conv2d::absorb_affine(const std::vector<float>& scale, const std::vector<float>& shift) {
  const std::int64_t per_output = weight.numel() / params_.out_channels;
  if (static_cast<std::int64_t>(scale.size()) != params_.out_channels || scale.size() != shift.size()) {
    throw std::invalid_argument("absorb_affine: one scale and shift per output channel expected");
  }
  if (!has_bias_) {
    has_bias_ = true;
    bias = Tensor({params_.out_channels});
    bias_grad = Tensor({params_.out_channels});
  }
  for (std::int64_t c = 0; c < params_.out_channels; ++c) {
    const float s = scale[static_cast<std::size_t>(c)];
    for (std::int64_t i = 0; i < per_output; ++i) weight[c * per_output + i] *= s;
    bias[c] = bias[c] * s + shift[static_cast<std::size_t>(c)];
  }
}

// ---------------------------------------------------------------- BatchNorm2d

BatchNorm2d::BatchNorm2d(std::int64_t channels, BatchNormParams params)
    : gamma({channels}, 1.0f),
      gamma_grad({channels}),
      beta({channels}),
      beta_grad({channels}),
      running_mean({channels}),
      running_var({channels}, 1.0f),
      params_(params) {}

Shape BatchNorm2d::output_shape(const Shape& input) const {
  if (input.size() < 2 || input[1] != gamma.numel()) {
    throw std::invalid_argument("batchnorm over " + std::to_string(gamma.numel()) + " channels given " +
                                shape_string(input));
  }
  return input;
}

Tensor BatchNorm2d::forward(Tensor input, Mode mode) {
  last_mode_ = mode;
  Tensor output;
  if (mode == Mode::train) {
    batchnorm_forward_train(input, gamma, beta, running_mean, running_var, params_, output, cache_);
    ++num_batches_tracked;
    input_ = Tensor();
    return output;
  }
  batchnorm_forward_eval(input, gamma, beta, running_mean, running_var, params_, mode == Mode::eval ? output : input);
  if (mode == Mode::eval) {
    input_ = std::move(input);
    return output;
  }
  input_ = Tensor();
  return input;
}

Tensor BatchNorm2d::backward(const Tensor& grad_output) {
  Tensor grad_input;
  if (last_mode_ == Mode::train) {
    batchnorm_backward_train(grad_output, gamma, cache_, grad_input, gamma_grad, beta_grad);
  } else if (last_mode_ == Mode::eval && !input_.empty()) {
    batchnorm_backward_eval(input_, grad_output, gamma, running_mean, running_var, params_, grad_input, gamma_grad,
                            beta_grad);
  } else {
    no_forward(kind());
  }
  return grad_input;
}

void BatchNorm2d::collect_state(const std::string& prefix, std::vector<StateEntry>& out) {
  out.push_back({join_name(prefix, "weight"), &gamma, &gamma_grad, nullptr});
  out.push_back({join_name(prefix, "bias"), &beta, &beta_grad, nullptr});
  out.push_back({join_name(prefix, "running_mean"), &running_mean, nullptr, nullptr});
  out.push_back({join_name(prefix, "running_var"), &running_var, nullptr, nullptr});
  out.push_back({join_name(prefix, "num_batches_tracked"), nullptr, nullptr, &num_batches_tracked});
}

void BatchNorm2d::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, output_shape(input));
  const std::int64_t elements = shape_numel(input);
  c.elementwise["batchnorm"] = elements;
  c.in_place = true;
  c.paper_macs = 2 * elements;
  c.parameters = gamma.numel() + beta.numel();
  context.add(std::move(c));
}

// ---------------------------------------------------------------- activations

Tensor ActivationLayer::forward(Tensor input, Mode mode) {
  if (mode == Mode::inference) {
    input_ = Tensor();
    activation_forward(activation_, input, input);
    return input;
  }
  Tensor output;
  activation_forward(activation_, input, output);
  input_ = std::move(input);
  return output;
}

Tensor ActivationLayer::backward(const Tensor& grad_output) {
  if (input_.empty()) no_forward(kind());
  Tensor grad_input;
  activation_backward(activation_, input_, grad_output, grad_input);
  return grad_input;
}

void ActivationLayer::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, input);
  c.elementwise[activation_name(activation_)] = shape_numel(input);
  c.in_place = true;
  context.add(std::move(c));
}

// ---------------------------------------------------------------- Linear

Linear::Linear(std::int64_t in_features, std::int64_t out_features, bool bias)
    : weight({out_features, in_features}),
      weight_grad({out_features, in_features}),
      in_(in_features),
      out_(out_features),
      has_bias_(bias) {
  if (in_features <= 0 || out_features <= 0) throw std::invalid_argument("linear: feature counts must be positive");
  if (bias) {
    this->bias = Tensor({out_features});
    bias_grad = Tensor({out_features});
  }
}

Shape Linear::output_shape(const Shape& input) const {
  if (input.empty() || input[0] <= 0 || shape_numel(input) != input[0] * in_) {
    throw std::invalid_argument("linear with " + std::to_string(in_) + " inputs given " + shape_string(input));
  }
  return {input[0], out_};
}

Tensor Linear::forward(Tensor input, Mode mode) {
  const Shape out_shape = output_shape(input.shape());
  Tensor output(out_shape);
  const std::int64_t n = out_shape[0];
  gemm(false, true, n, out_, in_, input.data(), weight.data(), output.data(), false);
  if (has_bias_) {
    for (std::int64_t b = 0; b < n; ++b)
      for (std::int64_t o = 0; o < out_; ++o) output[b * out_ + o] += bias[o];
  }
  input_ = mode == Mode::inference ? Tensor() : std::move(input);
  return output;
}

Tensor Linear::backward(const Tensor& grad_output) {
  if (input_.empty()) no_forward(kind());
  const std::int64_t n = input_.dim(0);
  if (grad_output.numel() != n * out_) throw std::invalid_argument("linear backward: wrong gradient shape");
  gemm(true, false, out_, in_, n, grad_output.data(), input_.data(), weight_grad.data(), true);
  if (has_bias_) {
    for (std::int64_t o = 0; o < out_; ++o) {
      float sum = 0.0f;
      for (std::int64_t b = 0; b < n; ++b) sum += grad_output[b * out_ + o];
      bias_grad[o] += sum;
    }
  }
  Tensor grad_input(input_.shape());
  gemm(false, false, n, in_, out_, grad_output.data(), weight.data(), grad_input.data(), false);
  return grad_input;
}

void Linear::collect_state(const std::string& prefix, std::vector<StateEntry>& out) {
  out.push_back({join_name(prefix, "weight"), &weight, &weight_grad, nullptr});
  if (has_bias_) out.push_back({join_name(prefix, "bias"), &bias, &bias_grad, nullptr});
}

void Linear::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, output_shape(input));
  const std::int64_t outputs = shape_numel(c.output_shape);
  c.macs = outputs * in_;
  c.paper_macs = outputs * (2 * in_ - 1 + (has_bias_ ? 1 : 0));
  if (has_bias_) c.elementwise["bias_add"] = outputs;
  c.parameters = weight.numel() + (has_bias_ ? bias.numel() : 0);
  context.add(std::move(c));
}

void Linear::initialise(sim::RandomStream& random) {
  for (std::int64_t i = 0; i < weight.numel(); ++i) weight[i] = static_cast<float>(random.normal(0.0, 0.01));
  if (has_bias_) bias.fill(0.0f);
}

// ---------------------------------------------------------------- Dropout

Dropout::Dropout(double probability) : probability_(probability), random_(0, "nn/dropout") {
  if (!(probability >= 0.0 && probability < 1.0)) throw std::invalid_argument("dropout probability must be in [0, 1)");
}

Tensor Dropout::forward(Tensor input, Mode mode) {
  last_mode_ = mode;
  if (mode != Mode::train) {
    mask_.clear();
    return input;
  }
  const float keep_scale = static_cast<float>(1.0 / (1.0 - probability_));
  mask_.resize(static_cast<std::size_t>(input.numel()));
  for (std::int64_t i = 0; i < input.numel(); ++i) {
    const float m = random_.bernoulli(probability_) ? 0.0f : keep_scale;
    mask_[static_cast<std::size_t>(i)] = m;
    input[i] *= m;
  }
  return input;
}

Tensor Dropout::backward(const Tensor& grad_output) {
  if (last_mode_ == Mode::inference) no_forward(kind());
  Tensor grad_input = grad_output;
  if (last_mode_ == Mode::train) {
    if (static_cast<std::int64_t>(mask_.size()) != grad_output.numel()) no_forward(kind());
    for (std::int64_t i = 0; i < grad_input.numel(); ++i) grad_input[i] *= mask_[static_cast<std::size_t>(i)];
  }
  return grad_input;
}

void Dropout::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, input);
  c.in_place = true;
  context.add(std::move(c));
}

void Dropout::seed_streams(std::uint64_t seed, const std::string& prefix) {
  random_ = sim::RandomStream(seed, "nn/dropout/" + prefix);
}

// ---------------------------------------------------------------- pools

Shape AdaptiveAvgPool2d::output_shape(const Shape& input) const {
  if (input.size() != 4) throw std::invalid_argument("adaptive average pool expects NCHW, got " + shape_string(input));
  return {input[0], input[1], out_h_, out_w_};
}

Tensor AdaptiveAvgPool2d::forward(Tensor input, Mode) {
  Tensor output;
  adaptive_avg_pool_forward(input, out_h_, out_w_, output);
  input_shape_ = input.shape();
  return output;
}

Tensor AdaptiveAvgPool2d::backward(const Tensor& grad_output) {
  if (input_shape_.empty()) no_forward(kind());
  Tensor grad_input;
  adaptive_avg_pool_backward(input_shape_, grad_output, grad_input);
  return grad_input;
}

void AdaptiveAvgPool2d::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, output_shape(input));
  const std::int64_t outputs = shape_numel(c.output_shape);
  // THOP 2020: (floor(h / out_h) * floor(w / out_w) adds + 1 division) per output element.
  c.paper_macs = outputs * ((input[2] / out_h_) * (input[3] / out_w_) + 1);
  c.elementwise["pool_add"] = shape_numel(input);
  c.elementwise["pool_scale"] = outputs;
  context.add(std::move(c));
}

Tensor AvgPool2d::forward(Tensor input, Mode) {
  Tensor output;
  avg_pool_forward(input, params_, output);
  input_shape_ = input.shape();
  return output;
}

Tensor AvgPool2d::backward(const Tensor& grad_output) {
  if (input_shape_.empty()) no_forward(kind());
  Tensor grad_input;
  avg_pool_backward(input_shape_, grad_output, params_, grad_input);
  return grad_input;
}

void AvgPool2d::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, output_shape(input));
  const std::int64_t outputs = shape_numel(c.output_shape);
  c.paper_macs = thop_visible_ ? outputs : 0;  // THOP 2020: 1 per output of a pool module
  std::int64_t window_elements = 0;
  for (std::int64_t oy = 0; oy < c.output_shape[2]; ++oy)
    for (std::int64_t ox = 0; ox < c.output_shape[3]; ++ox)
      window_elements += (std::min(input[2], oy * params_.stride + params_.kernel) - oy * params_.stride) *
                         (std::min(input[3], ox * params_.stride + params_.kernel) - ox * params_.stride);
  c.elementwise["pool_add"] = window_elements * input[0] * input[1];
  c.elementwise["pool_scale"] = outputs;
  context.add(std::move(c));
}

Tensor MaxPool2d::forward(Tensor input, Mode) {
  Tensor output;
  max_pool_forward(input, params_, output, argmax_);
  input_shape_ = input.shape();
  return output;
}

Tensor MaxPool2d::backward(const Tensor& grad_output) {
  if (input_shape_.empty()) no_forward(kind());
  Tensor grad_input;
  max_pool_backward(input_shape_, grad_output, argmax_, grad_input);
  return grad_input;
}

void MaxPool2d::count(const Shape& input, const std::string& name, CountContext& context) const {
  LayerCount c = make_count(name, kind(), input, output_shape(input));
  std::int64_t compares = 0;
  for (std::int64_t oy = 0; oy < c.output_shape[2]; ++oy)
    for (std::int64_t ox = 0; ox < c.output_shape[3]; ++ox)
      compares += (std::min(input[2], oy * params_.stride + params_.kernel) - oy * params_.stride) *
                      (std::min(input[3], ox * params_.stride + params_.kernel) - ox * params_.stride) -
                  1;
  c.elementwise["max_compare"] = compares * input[0] * input[1];
  context.add(std::move(c));
}

// ---------------------------------------------------------------- Sequential

Sequential& Sequential::add(LayerPtr layer) { return add(std::to_string(children_.size()), std::move(layer)); }

Sequential& Sequential::add(std::string name, LayerPtr layer) {
  children_.emplace_back(std::move(name), std::move(layer));
  return *this;
}

Shape Sequential::output_shape(const Shape& input) const {
  Shape shape = input;
  for (const auto& [name, layer] : children_) shape = layer->output_shape(shape);
  return shape;
}

Tensor Sequential::forward(Tensor input, Mode mode) {
  for (auto& [name, layer] : children_) input = layer->forward(std::move(input), mode);
  return input;
}

Tensor Sequential::backward(const Tensor& grad_output) {
  if (children_.empty()) return grad_output;
  // The last child reads grad_output directly: no copy of it.
  auto it = children_.rbegin();
  Tensor grad = it->second->backward(grad_output);
  for (++it; it != children_.rend(); ++it) grad = it->second->backward(grad);
  return grad;
}

void Sequential::collect_state(const std::string& prefix, std::vector<StateEntry>& out) {
  for (auto& [name, layer] : children_) layer->collect_state(join_name(prefix, name), out);
}

void Sequential::count(const Shape& input, const std::string& name, CountContext& context) const {
  Shape shape = input;
  for (const auto& [child_name, layer] : children_) {
    layer->count(shape, join_name(name, child_name), context);
    shape = layer->output_shape(shape);
  }
}

void Sequential::initialise(sim::RandomStream& random) {
  for (auto& [name, layer] : children_) layer->initialise(random);
}

void Sequential::seed_streams(std::uint64_t seed, const std::string& prefix) {
  for (auto& [name, layer] : children_) layer->seed_streams(seed, join_name(prefix, name));
}

void Sequential::fold_batchnorm() {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    children_[i].second->fold_batchnorm();
    if (i + 1 >= children_.size()) continue;
    auto* conv = dynamic_cast<Conv2d*>(children_[i].second.get());
    auto* bn = dynamic_cast<BatchNorm2d*>(children_[i + 1].second.get());
    if (!conv || !bn) continue;
    std::vector<float> scale, shift;
    batchnorm_affine(bn->gamma, bn->beta, bn->running_mean, bn->running_var, bn->params(), scale, shift);
    conv->absorb_affine(scale, shift);
    // Keep the slot so the remaining children keep their state names.
    children_[i + 1].second = std::make_unique<Identity>();
  }
}

void Sequential::replace_layers(const LayerReplacer& replace) {
  for (auto& [name, layer] : children_) {
    layer->replace_layers(replace);
    layer = replace(std::move(layer));
  }
}

// ---------------------------------------------------------------- Residual

Residual::Residual(std::string body_name, LayerPtr body, bool shortcut)
    : body_name_(std::move(body_name)), body_(std::move(body)), shortcut_(shortcut) {}

Shape Residual::output_shape(const Shape& input) const {
  Shape out = body_->output_shape(input);
  if (shortcut_ && out != input) {
    throw std::invalid_argument("residual shortcut: body maps " + shape_string(input) + " to " + shape_string(out));
  }
  return out;
}

Tensor Residual::forward(Tensor input, Mode mode) {
  if (!shortcut_) return body_->forward(std::move(input), mode);
  Tensor output = body_->forward(input, mode);
  if (output.shape() != input.shape()) output_shape(input.shape());
  add_into(output.data(), input.data(), output.numel());
  return output;
}

Tensor Residual::backward(const Tensor& grad_output) {
  Tensor grad = body_->backward(grad_output);
  if (shortcut_) add_into(grad.data(), grad_output.data(), grad.numel());
  return grad;
}

void Residual::collect_state(const std::string& prefix, std::vector<StateEntry>& out) {
  body_->collect_state(join_name(prefix, body_name_), out);
}

void Residual::count(const Shape& input, const std::string& name, CountContext& context) const {
  const std::int64_t held = shortcut_ ? bytes_of(input) : 0;
  context.held_bytes += held;
  body_->count(input, join_name(name, body_name_), context);
  context.held_bytes -= held;
  if (shortcut_) {
    LayerCount c = make_count(join_name(name, "add"), "residual_add", input, input);
    c.elementwise["residual_add"] = shape_numel(input);
    c.in_place = true;
    context.add(std::move(c));
  }
}

void Residual::initialise(sim::RandomStream& random) { body_->initialise(random); }
void Residual::seed_streams(std::uint64_t seed, const std::string& prefix) {
  body_->seed_streams(seed, join_name(prefix, body_name_));
}
void Residual::fold_batchnorm() { body_->fold_batchnorm(); }
void Residual::replace_layers(const LayerReplacer& replace) {
  body_->replace_layers(replace);
  body_ = replace(std::move(body_));
}

// ---------------------------------------------------------------- Concat

Concat& Concat::add(std::string name, LayerPtr branch) {
  branches_.emplace_back(std::move(name), std::move(branch));
  return *this;
}

Shape Concat::output_shape(const Shape& input) const {
  if (branches_.empty()) throw std::invalid_argument("concat without branches");
  Shape out;
  for (const auto& [name, branch] : branches_) {
    const Shape s = branch->output_shape(input);
    if (out.empty()) {
      out = s;
    } else {
      if (s.size() != out.size() || s[0] != out[0] || !std::equal(s.begin() + 2, s.end(), out.begin() + 2)) {
        throw std::invalid_argument("concat branches disagree: " + shape_string(s) + " vs " + shape_string(out));
      }
      out[1] += s[1];
    }
  }
  return out;
}

Tensor Concat::forward(Tensor input, Mode mode) {
  const Shape out_shape = output_shape(input.shape());
  Tensor output(out_shape);
  const std::int64_t n = out_shape[0], plane = out_shape[0] == 0 ? 0 : output.numel() / (n * out_shape[1]);
  branch_channels_.clear();
  std::int64_t channel_offset = 0;
  for (auto& [name, branch] : branches_) {
    const Tensor part = branch->forward(input, mode);
    const std::int64_t channels = part.dim(1);
    branch_channels_.push_back(channels);
    for (std::int64_t b = 0; b < n; ++b) {
      std::copy(part.data() + b * channels * plane, part.data() + (b + 1) * channels * plane,
                output.data() + (b * out_shape[1] + channel_offset) * plane);
    }
    channel_offset += channels;
  }
  return output;
}

Tensor Concat::backward(const Tensor& grad_output) {
  if (branch_channels_.size() != branches_.size()) no_forward(kind());
  const std::int64_t n = grad_output.dim(0), total = grad_output.dim(1);
  const std::int64_t plane = grad_output.numel() / (n * total);
  Tensor grad_input;
  std::int64_t channel_offset = 0;
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    const std::int64_t channels = branch_channels_[i];
    Shape part_shape = grad_output.shape();
    part_shape[1] = channels;
    Tensor part(part_shape);
    for (std::int64_t b = 0; b < n; ++b) {
      const float* src = grad_output.data() + (b * total + channel_offset) * plane;
      std::copy(src, src + channels * plane, part.data() + b * channels * plane);
    }
    const Tensor g = branches_[i].second->backward(part);
    if (grad_input.empty()) {
      grad_input = g;
    } else {
      for (std::int64_t j = 0; j < g.numel(); ++j) grad_input[j] += g[j];
    }
    channel_offset += channels;
  }
  return grad_input;
}

void Concat::collect_state(const std::string& prefix, std::vector<StateEntry>& out) {
  for (auto& [name, branch] : branches_) branch->collect_state(join_name(prefix, name), out);
}

void Concat::count(const Shape& input, const std::string& name, CountContext& context) const {
  const std::int64_t saved = context.held_bytes;
  context.held_bytes += bytes_of(input);  // the input stays alive until the last branch ran
  for (const auto& [branch_name, branch] : branches_) {
    branch->count(input, join_name(name, branch_name), context);
    context.held_bytes += bytes_of(branch->output_shape(input));
  }
  context.held_bytes = saved;
}

void Concat::initialise(sim::RandomStream& random) {
  for (auto& [name, branch] : branches_) branch->initialise(random);
}
void Concat::seed_streams(std::uint64_t seed, const std::string& prefix) {
  for (auto& [name, branch] : branches_) branch->seed_streams(seed, join_name(prefix, name));
}
void Concat::fold_batchnorm() {
  for (auto& [name, branch] : branches_) branch->fold_batchnorm();
}
void Concat::replace_layers(const LayerReplacer& replace) {
  for (auto& [name, branch] : branches_) {
    branch->replace_layers(replace);
    branch = replace(std::move(branch));
  }
}

// ---------------------------------------------------------------- SqueezeExcite

SqueezeExcite::SqueezeExcite(std::int64_t channels, std::int64_t reduced) : channels_(channels) {
  fc_.add(std::make_unique<Linear>(channels, reduced, false));
  fc_.add(std::make_unique<ActivationLayer>(Activation::relu));
  fc_.add(std::make_unique<Linear>(reduced, channels, false));
  fc_.add(std::make_unique<ActivationLayer>(Activation::hsigmoid));
}

Tensor SqueezeExcite::forward(Tensor input, Mode mode) {
  if (input.rank() != 4 || input.dim(1) != channels_) {
    throw std::invalid_argument("squeeze-excite over " + std::to_string(channels_) + " channels given " +
                                shape_string(input.shape()));
  }
  const std::int64_t n = input.dim(0), plane = input.dim(2) * input.dim(3);
  Tensor pooled({n, channels_});
  // Blocks of images in parallel; every (image, channel) value is computed as in a serial loop.
  for_image_blocks(n, channels_ * plane, [&](std::int64_t b) {
    for (std::int64_t i = b * channels_; i < (b + 1) * channels_; ++i) {
      const float* x = input.data() + i * plane;
      float sum = 0.0f;
      for (std::int64_t j = 0; j < plane; ++j) sum += x[j];
      pooled[i] = sum / static_cast<float>(plane);
    }
  });
  Tensor gate = fc_.forward(std::move(pooled), mode);
  // At inference the input is scaled in place; otherwise it is kept for the backward pass.
  Tensor output;
  if (mode == Mode::inference) {
    output = std::move(input);
  } else {
    output = input;
  }
  for_image_blocks(n, channels_ * plane, [&](std::int64_t b) {
    for (std::int64_t i = b * channels_; i < (b + 1) * channels_; ++i) {
      float* y = output.data() + i * plane;
      const float g = gate[i];
      for (std::int64_t j = 0; j < plane; ++j) y[j] *= g;
    }
  });
  if (mode != Mode::inference) {
    input_ = std::move(input);
    gate_ = std::move(gate);
  } else {
    input_ = Tensor();
    gate_ = Tensor();
  }
  return output;
}

Tensor SqueezeExcite::backward(const Tensor& grad_output) {
  if (input_.empty()) no_forward(kind());
  const std::int64_t n = input_.dim(0), plane = input_.dim(2) * input_.dim(3);
  Tensor grad_gate({n, channels_});
  Tensor grad_input(input_.shape());
  for_image_blocks(n, channels_ * plane, [&](std::int64_t b) {
    for (std::int64_t i = b * channels_; i < (b + 1) * channels_; ++i) {
      const float* x = input_.data() + i * plane;
      const float* g = grad_output.data() + i * plane;
      float* d = grad_input.data() + i * plane;
      float sum = 0.0f;
      for (std::int64_t j = 0; j < plane; ++j) {
        sum += g[j] * x[j];
        d[j] = g[j] * gate_[i];
      }
      grad_gate[i] = sum;
    }
  });
  const Tensor grad_pooled = fc_.backward(grad_gate);
  for_image_blocks(n, channels_ * plane, [&](std::int64_t b) {
    for (std::int64_t i = b * channels_; i < (b + 1) * channels_; ++i) {
      const float share = grad_pooled[i] / static_cast<float>(plane);
      float* d = grad_input.data() + i * plane;
      for (std::int64_t j = 0; j < plane; ++j) d[j] += share;
    }
  });
  return grad_input;
}

void SqueezeExcite::collect_state(const std::string& prefix, std::vector<StateEntry>& out) {
  fc_.collect_state(join_name(prefix, "fc"), out);
}

void SqueezeExcite::count(const Shape& input, const std::string& name, CountContext& context) const {
  if (input.size() != 4 || input[1] != channels_) {
    throw std::invalid_argument("squeeze-excite over " + std::to_string(channels_) + " channels given " +
                                shape_string(input));
  }
  const Shape pooled{input[0], channels_};
  context.held_bytes += bytes_of(input);
  LayerCount pool = make_count(join_name(name, "avg_pool"), "adaptive_avg_pool", input, pooled);
  pool.paper_macs = shape_numel(pooled) * (input[2] * input[3] + 1);
  pool.elementwise["pool_add"] = shape_numel(input);
  pool.elementwise["pool_scale"] = shape_numel(pooled);
  context.add(std::move(pool));
  fc_.count(pooled, join_name(name, "fc"), context);
  context.held_bytes -= bytes_of(input);
  LayerCount scale = make_count(join_name(name, "scale"), "se_scale", input, input);
  scale.elementwise["se_scale"] = shape_numel(input);
  scale.in_place = true;
  context.add(std::move(scale));
}

void SqueezeExcite::initialise(sim::RandomStream& random) { fc_.initialise(random); }
void SqueezeExcite::replace_layers(const LayerReplacer& replace) { fc_.replace_layers(replace); }

// ---------------------------------------------------------------- whole-model helpers

std::vector<StateEntry> state_of(Layer& model) {
  std::vector<StateEntry> entries;
  model.collect_state("", entries);
  return entries;
}

std::vector<StateEntry> parameters_of(Layer& model) {
  std::vector<StateEntry> params;
  for (StateEntry& e : state_of(model))
    if (e.grad) params.push_back(e);
  return params;
}

void zero_gradients(Layer& model) {
  for (StateEntry& e : parameters_of(model)) e.grad->fill(0.0f);
}

ModelCounts count_model(const Layer& model, const Shape& input_shape) {
  CountContext context;
  model.count(input_shape, "", context);
  return summarise(std::move(context.layers), context.peak_bytes);
}

}  // namespace mite::nn
