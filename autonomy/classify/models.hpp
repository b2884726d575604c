#pragma once
// The classifier zoo, built layer by layer from specs/microbotnet.md: MicroBotNet at any width,
// input channels and input size, and the paper's baselines. State names follow the PyTorch
// reference code (see docs/MODELS.md).
#include <cstdint>
#include <memory>
#include <string>

#include "autonomy/nn/layers.hpp"
#include "autonomy/nn/safetensors.hpp"

namespace mite::classify {

// The reference code's channel rounding (_make_divisible with divisor 8).
std::int64_t div8(double value);

enum class Family { microbotnet, mobilenet_v3_small, mobilenet_v1, fd_mobilenet, squeezenet };

// "microbotnet", "mobilenetv3-small", "mobilenet-v1", "fd-mobilenet", "squeezenet".
std::string family_name(Family family);
// Inverse of family_name; throws std::invalid_argument listing the accepted names.
Family parse_family(const std::string& name);

struct ModelSpec {
  Family family = Family::microbotnet;
  double width = 0.32;  // ignored by SqueezeNet
  std::int64_t input_channels = 3;
  std::int64_t input_size = 32;  // square input
  std::int64_t classes = 10;
  double dropout = -1.0;  // head dropout; negative = the family's default (0.2, SqueezeNet 0.6)
};

// "MicroBotNet x0.32" / "SqueezeNet".
std::string display_name(const ModelSpec& spec);
// [1, channels, size, size].
nn::Shape input_shape(const ModelSpec& spec, std::int64_t batch = 1);

// Builds the untrained network (weights zero; call initialise()). Throws on a bad spec.
std::unique_ptr<nn::Sequential> build_model(const ModelSpec& spec);
// Builds and draws initial weights from the stream ("classify/init/<family>") under `seed`,
// and seeds the dropout streams.
std::unique_ptr<nn::Sequential> build_initialised_model(const ModelSpec& spec, std::uint64_t seed);

// Weight files mite wrote before the authors' `lastBN` names were adopted (2026-12-21) name a
// MicroBotNet residual block's projection BN `features.N.conv.8.*`: returns `file` with each such
// tensor renamed to the model's `features.N.conv.8.lastBN.*`, where the model has that name and
// the file does not. Every other name is left alone, so loading stays strict.
nn::SafetensorsFile with_legacy_names_updated(nn::Layer& model, nn::SafetensorsFile file);

// The one module THOP 2020 counted twice, if any (SqueezeNet's head pool was registered under
// two names): its name in the counts, so the published figure can be reproduced from ours.
std::string thop_double_counted_layer(const ModelSpec& spec);

}  // namespace mite::classify
