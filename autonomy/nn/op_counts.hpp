#pragma once
// What one forward pass of a layer does, counted (never priced): true multiply-accumulates,
// element-wise operations by kind, parameters, activation sizes, and the count the paper's
// tables use (THOP, early 2020), which differs from the true figure by design.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "autonomy/nn/tensor.hpp"
#include "sim/op_counts.hpp"

namespace mite::nn {

// Element-wise operation kinds, one operation per element touched:
//   "batchnorm"    one scale-and-shift (unfolded BN at inference)
//   "bias_add"     one add (conv/linear bias, including a BN folded into its conv)
//   "relu", "relu6", "hswish", "hsigmoid"   one activation evaluation
//   "se_scale"     one multiply of a channel by its squeeze-excite gate
//   "residual_add" one add of the shortcut
//   "pool_add"     one add into an average (per pooled input element)
//   "pool_scale"   one division of a sum by the window size (per output element)
//   "max_compare"  one comparison of a max pool
//   "quantize"     one float -> int8 conversion (int8 layers' inputs)
//   "dequantize"   one int32 accumulator -> float conversion (int8 layers' outputs)
using ElementwiseCounts = std::map<std::string, std::int64_t>;

struct LayerCount {
  std::string name;  // state-dict style path, e.g. "features.3.conv.4"
  std::string kind;  // "conv2d", "batchnorm", "linear", ...
  Shape input_shape;
  Shape output_shape;
  std::int64_t macs = 0;        // true multiply-accumulates (conv and linear only)
  sim::Precision mac_precision = sim::Precision::fp32;  // int8 for int8 x int8 -> int32
  ElementwiseCounts elementwise;
  std::int64_t parameters = 0;  // trainable values (BN running statistics are buffers)
  std::int64_t paper_macs = 0;  // THOP 2020 convention, see specs/microbotnet.md
  bool in_place = false;        // output overwrites the input at inference (activations, scaling)
};

struct ModelCounts {
  std::vector<LayerCount> layers;
  std::int64_t macs = 0;
  // What energy/ prices: the MACs by precision, and every element-wise operation (a max pool's
  // compares among them) as one.
  sim::OpCounts ops;
  std::int64_t paper_macs = 0;
  std::int64_t parameters = 0;
  ElementwiseCounts elementwise;
  std::int64_t elementwise_total = 0;
  // Largest live activation set during the pass (inputs + outputs of the running layer, plus
  // tensors kept for a pending shortcut or concatenation), in float32 bytes.
  std::int64_t peak_activation_bytes = 0;
  // Sum of every layer's output, float32 bytes: what training keeps for the backward pass.
  std::int64_t total_activation_bytes = 0;
};

// Sums per-layer counts into totals; the peak is supplied by the caller (it depends on the graph).
ModelCounts summarise(std::vector<LayerCount> layers, std::int64_t peak_activation_bytes);

}  // namespace mite::nn
