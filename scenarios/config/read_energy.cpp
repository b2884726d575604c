#include "scenarios/config/read_energy.hpp"

namespace mite::scenarios {
namespace {

// Defaults of a robot's processor. energy/ deliberately has none; these are an assumption
// documented in docs/SCENARIOS.md: a Cortex-M4-class microcontroller at ~100 MHz, one MAC per cycle.
constexpr double kRobotMacsPerSecond = 100e6;

}  // namespace

energy::CostModel read_prices(ObjectReader o, Problems& problems, const energy::CostModel& defaults) {
  const std::size_t before = problems.messages.size();
  energy::CostModel m = defaults;
  const Range nn = Range::non_negative();
  m.mac_fp32_pj = o.number("mac_fp32_pj", m.mac_fp32_pj, nn);
  m.mac_int8_pj = o.number("mac_int8_pj", m.mac_int8_pj, nn);
  m.mac_ternary_pj = o.number("mac_ternary_pj", m.mac_ternary_pj, nn);
  m.elementwise_op_pj = o.number("elementwise_op_pj", m.elementwise_op_pj, nn);
  m.comparison_pj = o.number("comparison_pj", m.comparison_pj, nn);
  m.pixel_read_nj = o.number("pixel_read_nj", m.pixel_read_nj, nn);
  m.range_reading_nj = o.number("range_reading_nj", m.range_reading_nj, nn);
  m.radio_tx_nj_per_bit = o.number("radio_tx_nj_per_bit", m.radio_tx_nj_per_bit, nn);
  m.radio_rx_nj_per_bit = o.number("radio_rx_nj_per_bit", m.radio_rx_nj_per_bit, nn);
  m.networking_overhead = o.number("networking_overhead", m.networking_overhead, Range{1.0, 1e6, false, false});
  m.actuator_efficiency = o.number("actuator_efficiency", m.actuator_efficiency, Range::left_open(0.0, 1.0));
  m.actuator_static_power_w = o.number("actuator_static_power_w", m.actuator_static_power_w, nn);
  m.idle_power_w = o.number("idle_power_w", m.idle_power_w, nn);
  o.finish();
  add_field_problems(problems, o.path(), before, energy::validate(m));
  return m;
}

// energy/'s one rule for a capacity, so the reader and the account never disagree.
const Range kBatteryCapacityRange = Range::closed(energy::kMinBatteryCapacityJ, energy::kMaxBatteryCapacityJ);

std::optional<energy::BatteryParams> read_battery(ObjectReader o, Problems& problems) {
  if (!o.present()) {
    o.number("capacity_j", 0.0, kBatteryCapacityRange);  // documents the key
    return std::nullopt;
  }
  const std::size_t before = problems.messages.size();
  energy::BatteryParams b;
  b.capacity_j = o.required_number("capacity_j", kBatteryCapacityRange);
  o.finish();
  add_field_problems(problems, o.path(), before, energy::validate(b));
  return b;
}

sim::ProcessorParams read_processor(ObjectReader o, const sim::ProcessorParams& fallback, Problems& problems) {
  const std::size_t before = problems.messages.size();
  sim::ProcessorParams p;
  p.macs_per_second = o.number("macs_per_second", fallback.macs_per_second, Range::left_open(0.0, 1e18));
  p.elementwise_ops_per_second =
      o.number("elementwise_ops_per_second", fallback.elementwise_ops_per_second, Range::left_open(0.0, 1e18));
  o.finish();
  add_field_problems(problems, o.path(), before, p.validate());
  return p;
}

energy::BaseStation read_base_station(ObjectReader o, bool& shared_channel, Problems& problems) {
  energy::BaseStation b;
  // Assumption (docs/SCENARIOS.md): a laptop-class CPU, ~100 GMAC/s.
  b.processor = read_processor(o.object("processor"), sim::ProcessorParams{100e9, 100e9}, problems);
  b.prices = read_prices(o.object("prices"), problems);
  ObjectReader channel = o.object("channel");
  shared_channel = channel.boolean("shared", false);
  channel.finish();
  o.finish();
  return b;
}

sim::ProcessorParams default_robot_processor() { return {kRobotMacsPerSecond, kRobotMacsPerSecond}; }

}  // namespace mite::scenarios
