#include "energy/cost_model.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/problems.hpp"
#include "sim/numeric_divergence.hpp"

namespace mite::energy {

double mac_price_pj(const CostModel& model, Precision precision) {
  switch (precision) {
    case Precision::fp32: return model.mac_fp32_pj;
    case Precision::int8: return model.mac_int8_pj;
    case Precision::ternary: return model.mac_ternary_pj;
  }
  throw std::invalid_argument("unknown precision");
}

sim::Problems validate(const CostModel& model) {
  sim::Problems problems;
  sim::require_non_negative(problems, "mac_fp32_pj", model.mac_fp32_pj);
  sim::require_non_negative(problems, "mac_int8_pj", model.mac_int8_pj);
  sim::require_non_negative(problems, "mac_ternary_pj", model.mac_ternary_pj);
  sim::require_non_negative(problems, "elementwise_op_pj", model.elementwise_op_pj);
  sim::require_non_negative(problems, "comparison_pj", model.comparison_pj);
  sim::require_non_negative(problems, "pixel_read_nj", model.pixel_read_nj);
  sim::require_non_negative(problems, "range_reading_nj", model.range_reading_nj);
  sim::require_non_negative(problems, "radio_tx_nj_per_bit", model.radio_tx_nj_per_bit);
  sim::require_non_negative(problems, "radio_rx_nj_per_bit", model.radio_rx_nj_per_bit);
  if (!std::isfinite(model.networking_overhead) || model.networking_overhead < 1.0)
    problems.push_back("networking_overhead: expected a finite factor >= 1, got " +
                       sim::format_number(model.networking_overhead));
  if (!(model.actuator_efficiency > 0.0 && model.actuator_efficiency <= 1.0))
    problems.push_back("actuator_efficiency: expected a number in (0, 1], got " +
                       sim::format_number(model.actuator_efficiency));
  sim::require_non_negative(problems, "actuator_static_power_w", model.actuator_static_power_w);
  sim::require_non_negative(problems, "idle_power_w", model.idle_power_w);
  return problems;
}

double actuator_electrical_power_w(const CostModel& model, double mechanical_power_w) {
  if (!std::isfinite(mechanical_power_w))
    throw sim::NumericDivergence("mechanical power is not finite: " + sim::format_number(mechanical_power_w) + " W");
  if (mechanical_power_w < 0.0)
    throw std::invalid_argument("mechanical power must be >= 0 W, got " + sim::format_number(mechanical_power_w));
  return mechanical_power_w / model.actuator_efficiency + model.actuator_static_power_w;
}

}  // namespace mite::energy
