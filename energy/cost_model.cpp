#include "energy/cost_model.hpp"

#include <cmath>
#include <stdexcept>

#include "energy/format.hpp"
#include "sim/numeric_divergence.hpp"

namespace mite::energy {

namespace {

void require_nonnegative(std::vector<std::string>& problems, const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0)
    problems.push_back(std::string(field) + ": expected a finite number >= 0, got " + format_double(value));
}

}  // namespace

double mac_price_pj(const CostModel& model, Precision precision) {
  switch (precision) {
    case Precision::fp32: return model.mac_fp32_pj;
    case Precision::int8: return model.mac_int8_pj;
    case Precision::ternary: return model.mac_ternary_pj;
  }
  throw std::invalid_argument("unknown precision");
}

std::vector<std::string> validate(const CostModel& model) {
  std::vector<std::string> problems;
  require_nonnegative(problems, "mac_fp32_pj", model.mac_fp32_pj);
  require_nonnegative(problems, "mac_int8_pj", model.mac_int8_pj);
  require_nonnegative(problems, "mac_ternary_pj", model.mac_ternary_pj);
  require_nonnegative(problems, "elementwise_op_pj", model.elementwise_op_pj);
  require_nonnegative(problems, "comparison_pj", model.comparison_pj);
  require_nonnegative(problems, "pixel_read_nj", model.pixel_read_nj);
  require_nonnegative(problems, "radio_tx_nj_per_bit", model.radio_tx_nj_per_bit);
  require_nonnegative(problems, "radio_rx_nj_per_bit", model.radio_rx_nj_per_bit);
  if (!std::isfinite(model.networking_overhead) || model.networking_overhead < 1.0)
    problems.push_back("networking_overhead: expected a finite factor >= 1, got " +
                       format_double(model.networking_overhead));
  if (!(model.actuator_efficiency > 0.0 && model.actuator_efficiency <= 1.0))
    problems.push_back("actuator_efficiency: expected a number in (0, 1], got " +
                       format_double(model.actuator_efficiency));
  require_nonnegative(problems, "actuator_static_power_w", model.actuator_static_power_w);
  require_nonnegative(problems, "idle_power_w", model.idle_power_w);
  return problems;
}

double actuator_electrical_power_w(const CostModel& model, double mechanical_power_w) {
  if (!std::isfinite(mechanical_power_w))
    throw sim::NumericDivergence("mechanical power is not finite: " + format_double(mechanical_power_w) + " W");
  if (mechanical_power_w < 0.0)
    throw std::invalid_argument("mechanical power must be >= 0 W, got " + format_double(mechanical_power_w));
  return mechanical_power_w / model.actuator_efficiency + model.actuator_static_power_w;
}

}  // namespace mite::energy
