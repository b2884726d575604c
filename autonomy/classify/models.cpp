#include "autonomy/classify/models.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

namespace mite::classify {
namespace {

using nn::Activation;
using nn::ActivationLayer;
using nn::BatchNorm2d;
using nn::Conv2d;
using nn::Conv2dParams;
using nn::LayerPtr;
using nn::Sequential;

LayerPtr conv(std::int64_t in, std::int64_t out, std::int64_t kernel, std::int64_t stride, std::int64_t groups = 1,
              bool bias = false) {
  return std::make_unique<Conv2d>(Conv2dParams{in, out, kernel, stride, (kernel - 1) / 2, groups}, bias);
}
LayerPtr bn(std::int64_t channels) { return std::make_unique<BatchNorm2d>(channels); }
LayerPtr act(Activation kind) { return std::make_unique<ActivationLayer>(kind); }

// conv, BN, nonlinearity (the reference code's conv_3x3_bn / conv_1x1_bn).
LayerPtr conv_bn_act(std::int64_t in, std::int64_t out, std::int64_t kernel, std::int64_t stride, Activation nl) {
  auto s = std::make_unique<Sequential>();
  s->add(conv(in, out, kernel, stride)).add(bn(out)).add(act(nl));
  return s;
}

struct Bottleneck {
  std::int64_t kernel, expansion, out;
  bool se;
  Activation nl;
  std::int64_t stride;
};

// The reference InvertedResidual: body "conv"; SE after the depthwise BN and before the
// nonlinearity (in both block kinds); an Identity keeps the SE slot's index when the block has
// none, so state names match the PyTorch module indices. The authors' MicroBotNet code wraps a
// residual block's projection BN as `Sequential(OrderedDict(lastBN=...))`, so its names gain a
// ".lastBN" (the child's name carries it, keeping the BN the conv's sibling for folding).
LayerPtr inverted_residual(std::int64_t in, std::int64_t hidden, std::int64_t out, const Bottleneck& b,
                           bool residual_bn_is_last_bn) {
  auto body = std::make_unique<Sequential>();
  auto se = [&]() -> LayerPtr {
    if (b.se) return std::make_unique<nn::SqueezeExcite>(hidden, hidden / 4);
    return std::make_unique<nn::Identity>();
  };
  if (in == hidden) {
    body->add(conv(hidden, hidden, b.kernel, b.stride, hidden)).add(bn(hidden)).add(se()).add(act(b.nl));
  } else {
    body->add(conv(in, hidden, 1, 1)).add(bn(hidden)).add(act(b.nl));
    body->add(conv(hidden, hidden, b.kernel, b.stride, hidden)).add(bn(hidden)).add(se()).add(act(b.nl));
  }
  body->add(conv(hidden, out, 1, 1));
  const bool shortcut = b.stride == 1 && in == out;
  const std::string last_bn_index = std::to_string(body->size());
  body->add(shortcut && residual_bn_is_last_bn ? last_bn_index + ".lastBN" : last_bn_index, bn(out));
  return std::make_unique<nn::Residual>("conv", std::move(body), shortcut);
}

double default_dropout(const ModelSpec& spec) {
  if (spec.dropout >= 0.0) return spec.dropout;
  return spec.family == Family::squeezenet ? 0.6 : 0.2;
}

// MicroBotNet and MobileNetV3-Small share blocks, last stage and head; they differ in the stem
// stride and the block list.
std::unique_ptr<Sequential> build_v3_family(const ModelSpec& spec, std::int64_t stem_stride,
                                            const std::vector<Bottleneck>& blocks, bool residual_bn_is_last_bn) {
  const double a = spec.width;
  auto features = std::make_unique<Sequential>();
  std::int64_t channels = div8(16 * a);
  features->add(conv_bn_act(spec.input_channels, channels, 3, stem_stride, Activation::hswish));
  std::int64_t expanded = channels;
  for (const Bottleneck& b : blocks) {
    const std::int64_t out = div8(b.out * a);
    expanded = div8(b.expansion * a);
    features->add(inverted_residual(channels, expanded, out, b, residual_bn_is_last_bn));
    channels = out;
  }
  // The reference code scales the last-stage width twice (exp_size is already scaled).
  const std::int64_t last = div8(static_cast<double>(expanded) * a);
  features->add(conv_bn_act(channels, last, 1, 1, Activation::hswish));
  features->add(std::make_unique<nn::AdaptiveAvgPool2d>(1, 1));
  const std::int64_t head = a > 1.0 ? div8(1024 * a) : 1024;
  features->add(conv(last, head, 1, 1));
  features->add(act(Activation::hswish));
  auto classifier = std::make_unique<Sequential>();
  classifier->add(std::make_unique<nn::Dropout>(default_dropout(spec)));
  classifier->add(std::make_unique<nn::Linear>(head, spec.classes, true));
  auto model = std::make_unique<Sequential>();
  model->add("features", std::move(features)).add("classifier", std::move(classifier));
  return model;
}

std::unique_ptr<Sequential> build_microbotnet(const ModelSpec& spec) {
  const Activation re = Activation::relu, hs = Activation::hswish;
  std::vector<Bottleneck> blocks{{3, 72, 24, false, re, 2},  {5, 96, 40, true, hs, 2},  {5, 240, 40, true, hs, 1},
                                 {5, 120, 48, true, hs, 1},  {5, 144, 48, true, hs, 1}, {5, 288, 96, true, hs, 2}};
  for (int i = 0; i < 4; ++i) blocks.push_back({5, 576, 96, true, hs, 1});
  return build_v3_family(spec, 2, blocks, /*residual_bn_is_last_bn=*/true);
}

std::unique_ptr<Sequential> build_mobilenet_v3_small(const ModelSpec& spec) {
  const Activation re = Activation::relu, hs = Activation::hswish;
  const std::vector<Bottleneck> blocks{
      {3, 16, 16, true, re, 1},  {3, 72, 24, false, re, 2}, {3, 88, 24, false, re, 1}, {5, 96, 40, true, hs, 2},
      {5, 240, 40, true, hs, 1}, {5, 240, 40, true, hs, 1}, {5, 120, 48, true, hs, 1}, {5, 144, 48, true, hs, 1},
      {5, 288, 96, true, hs, 2}, {5, 576, 96, true, hs, 1}, {5, 576, 96, true, hs, 1}};
  return build_v3_family(spec, 1, blocks, /*residual_bn_is_last_bn=*/false);
}

// MobileNet V1 and FD-MobileNet: depthwise-separable blocks with plain int() widths. State names
// are those of the CIFAR MobileNet of kuangliu/pytorch-cifar (models/mobilenet.py): conv1, bn1,
// layers.N.{conv1,bn1,conv2,bn2}, linear (docs/MODELS.md).
std::unique_ptr<Sequential> build_separable(const ModelSpec& spec,
                                            const std::vector<std::pair<std::int64_t, std::int64_t>>& blocks) {
  const double a = spec.width;
  auto model = std::make_unique<Sequential>();
  std::int64_t channels = static_cast<std::int64_t>(32 * a);
  model->add("conv1", conv(spec.input_channels, channels, 3, 1)).add("bn1", bn(channels));
  model->add("relu", act(Activation::relu));
  auto layers = std::make_unique<Sequential>();
  for (const auto& [c, stride] : blocks) {
    const std::int64_t out = static_cast<std::int64_t>(static_cast<double>(c) * a);
    auto block = std::make_unique<Sequential>();
    block->add("conv1", conv(channels, channels, 3, stride, channels)).add("bn1", bn(channels));
    block->add("relu1", act(Activation::relu));
    block->add("conv2", conv(channels, out, 1, 1)).add("bn2", bn(out)).add("relu2", act(Activation::relu));
    layers->add(std::move(block));
    channels = out;
  }
  model->add("layers", std::move(layers));
  const nn::Shape final_map = model->output_shape(input_shape(spec));
  // The CIFAR reference pools its final 2x2 map with F.avg_pool2d (invisible to THOP, so the
  // published counts omit it); other input sizes get the window that covers the whole map.
  model->add("avg_pool2d", std::make_unique<nn::AvgPool2d>(nn::PoolParams{final_map[2], final_map[2], false}, false));
  model->add("linear", std::make_unique<nn::Linear>(channels, spec.classes, true));
  return model;
}

// Pre-activation Fire: squeeze = conv1x1(relu(bn(x))); expand = [conv1x1, conv3x3] of relu(bn(squeeze)).
// Names as the paper's CIFAR SqueezeNet (the TTQ repository's vanilla_squeezenet/squeezenet.py):
// features.N.{squeeze_bn, squeeze, expand1x1_bn, expand1x1, expand3x3_bn, expand3x3}; the
// containers here are unnamed so they add nothing to the names.
LayerPtr fire(std::int64_t in, std::int64_t squeeze, std::int64_t expand, bool residual) {
  auto pre_act_conv = [](const std::string& name, std::int64_t cin, std::int64_t cout, std::int64_t kernel) {
    auto s = std::make_unique<Sequential>();
    s->add(name + "_bn", bn(cin)).add(name + "_activation", act(Activation::relu)).add(name, conv(cin, cout, kernel, 1));
    return s;
  };
  auto expand_branches = std::make_unique<nn::Concat>();
  expand_branches->add("", pre_act_conv("expand1x1", squeeze, expand, 1));
  expand_branches->add("", pre_act_conv("expand3x3", squeeze, expand, 3));
  auto body = std::make_unique<Sequential>();
  body->add("", pre_act_conv("squeeze", in, squeeze, 1));
  body->add("", std::move(expand_branches));
  return std::make_unique<nn::Residual>("", std::move(body), residual);
}

std::unique_ptr<Sequential> build_squeezenet(const ModelSpec& spec) {
  auto features = std::make_unique<Sequential>();
  auto max_pool = [] { return std::make_unique<nn::MaxPool2d>(nn::PoolParams{3, 2, true}); };
  features->add(conv(spec.input_channels, 64, 3, 1)).add(bn(64)).add(act(Activation::relu)).add(max_pool());
  features->add(fire(64, 16, 64, false)).add(fire(128, 16, 64, true)).add(max_pool());
  features->add(fire(128, 32, 128, false)).add(fire(256, 32, 128, true)).add(max_pool());
  features->add(fire(256, 48, 192, false)).add(fire(384, 48, 192, true));
  features->add(fire(384, 64, 256, false)).add(fire(512, 64, 256, true));
  auto classifier = std::make_unique<Sequential>();
  classifier->add(std::make_unique<nn::Dropout>(default_dropout(spec)));
  classifier->add(conv(512, spec.classes, 1, 1, 1, true));
  classifier->add(act(Activation::relu));
  classifier->add(std::make_unique<nn::AvgPool2d>(nn::PoolParams{4, 4, false}));
  auto model = std::make_unique<Sequential>();
  model->add("features", std::move(features)).add("classifier", std::move(classifier));
  return model;
}

}  // namespace

std::int64_t div8(double value) {
  std::int64_t n = std::max<std::int64_t>(8, static_cast<std::int64_t>(value + 4.0) / 8 * 8);
  if (static_cast<double>(n) < 0.9 * value) n += 8;
  return n;
}

std::string family_name(Family family) {
  switch (family) {
    case Family::microbotnet: return "microbotnet";
    case Family::mobilenet_v3_small: return "mobilenetv3-small";
    case Family::mobilenet_v1: return "mobilenet-v1";
    case Family::fd_mobilenet: return "fd-mobilenet";
    case Family::squeezenet: return "squeezenet";
  }
  throw std::invalid_argument("unknown model family");
}

Family parse_family(const std::string& name) {
  for (Family f : {Family::microbotnet, Family::mobilenet_v3_small, Family::mobilenet_v1, Family::fd_mobilenet,
                   Family::squeezenet}) {
    if (family_name(f) == name) return f;
  }
  throw std::invalid_argument("unknown model \"" + name +
                              "\"; expected one of microbotnet, mobilenetv3-small, mobilenet-v1, fd-mobilenet, "
                              "squeezenet");
}

std::string display_name(const ModelSpec& spec) {
  static const char* names[] = {"MicroBotNet", "MobileNetV3-Small", "MobileNet V1", "FD-MobileNet", "SqueezeNet"};
  const std::string base = names[static_cast<int>(spec.family)];
  if (spec.family == Family::squeezenet) return base;
  char width[32];
  std::snprintf(width, sizeof width, " x%.2f", spec.width);
  return base + width;
}

nn::Shape input_shape(const ModelSpec& spec, std::int64_t batch) {
  return {batch, spec.input_channels, spec.input_size, spec.input_size};
}

std::unique_ptr<Sequential> build_model(const ModelSpec& spec) {
  if (!(spec.width > 0.0) || spec.input_channels <= 0 || spec.input_size <= 0 || spec.classes <= 0) {
    throw std::invalid_argument("model spec needs a positive width, input channels, input size and class count");
  }
  std::unique_ptr<Sequential> model;
  switch (spec.family) {
    case Family::microbotnet: model = build_microbotnet(spec); break;
    case Family::mobilenet_v3_small: model = build_mobilenet_v3_small(spec); break;
    case Family::mobilenet_v1:
      model = build_separable(spec, {{64, 1}, {128, 2}, {128, 1}, {256, 2}, {256, 1}, {512, 2}, {512, 1},
                                     {512, 1}, {512, 1}, {512, 1}, {512, 1}, {1024, 2}, {1024, 1}});
      break;
    case Family::fd_mobilenet:
      model = build_separable(spec, {{64, 2}, {128, 2}, {128, 1}, {256, 2}, {256, 1}, {512, 2}, {512, 1},
                                     {512, 1}, {512, 1}, {512, 1}, {1024, 1}});
      break;
    case Family::squeezenet: model = build_squeezenet(spec); break;
  }
  // Fails early (with the layer's message) when the input is too small for the strides.
  model->output_shape(input_shape(spec));
  return model;
}

std::unique_ptr<Sequential> build_initialised_model(const ModelSpec& spec, std::uint64_t seed) {
  auto model = build_model(spec);
  sim::RandomStream random(seed, "classify/init/" + family_name(spec.family));
  model->initialise(random);
  model->seed_streams(seed, "classify");
  return model;
}

nn::SafetensorsFile with_legacy_names_updated(nn::Layer& model, nn::SafetensorsFile file) {
  static const std::string marker = ".lastBN.";
  std::set<std::string> in_file;
  for (const nn::NamedTensor& t : file.tensors) in_file.insert(t.name);
  for (const nn::StateEntry& e : nn::state_of(model)) {
    const std::size_t at = e.name.find(marker);
    if (at == std::string::npos || in_file.count(e.name)) continue;
    const std::string legacy = e.name.substr(0, at) + e.name.substr(at + marker.size() - 1);
    for (nn::NamedTensor& t : file.tensors)
      if (t.name == legacy) t.name = e.name;
  }
  return file;
}

std::string thop_double_counted_layer(const ModelSpec& spec) {
  return spec.family == Family::squeezenet ? "classifier.3" : "";
}

}  // namespace mite::classify
