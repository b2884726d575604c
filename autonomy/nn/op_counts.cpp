#include "autonomy/nn/op_counts.hpp"

namespace mite::nn {

ModelCounts summarise(std::vector<LayerCount> layers, std::int64_t peak_activation_bytes) {
  ModelCounts totals;
  for (const LayerCount& layer : layers) {
    totals.macs += layer.macs;
    totals.ops.macs(layer.mac_precision) += layer.macs;
    totals.paper_macs += layer.paper_macs;
    totals.parameters += layer.parameters;
    for (const auto& [kind, count] : layer.elementwise) {
      totals.elementwise[kind] += count;
      totals.elementwise_total += count;
    }
    totals.total_activation_bytes += shape_numel(layer.output_shape) * 4;
  }
  totals.ops.elementwise_ops = totals.elementwise_total;
  totals.layers = std::move(layers);
  totals.peak_activation_bytes = peak_activation_bytes;
  return totals;
}

}  // namespace mite::nn
