#include "energy/placement.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/problems.hpp"

namespace mite::energy {

namespace {

sim::Time checked_time_add(sim::Time a, sim::Time b) {
  sim::Time sum = 0;
  if (__builtin_add_overflow(a, b, &sum)) throw std::overflow_error("latency overflows int64 ns");
  return sum;
}

// Air time of a transfer plus its one-way latency; nothing at all if it carries no bits.
sim::Time transfer_time(std::int64_t bits_on_air, const sim::LinkParams& link) {
  if (bits_on_air == 0) return 0;
  return checked_time_add(sim::duration_for(bits_on_air, link.bitrate_bps), link.latency);
}

sim::Time compute_time(const sim::OpCounts& work, const sim::ProcessorParams& processor) {
  std::int64_t other_ops = 0;
  if (__builtin_add_overflow(work.elementwise_ops, work.comparisons, &other_ops))
    throw std::overflow_error("operation count overflows int64");
  return checked_time_add(sim::duration_for(work.total_macs(), processor.macs_per_second),
                          sim::duration_for(other_ops, processor.elementwise_ops_per_second));
}

}  // namespace

sim::Problems validate(const BaseStation& base) {
  sim::Problems problems;
  sim::append_nested(problems, "processor", base.processor.validate());
  sim::append_nested(problems, "prices", validate(base.prices));
  return problems;
}

std::int64_t packets_for(std::int64_t payload_bits, const sim::LinkParams& link) {
  if (payload_bits < 0) throw std::invalid_argument("payload bits must be >= 0");
  if (link.payload_bits_per_packet <= 0) throw std::invalid_argument("payload_bits_per_packet must be > 0");
  return payload_bits / link.payload_bits_per_packet +
         (payload_bits % link.payload_bits_per_packet != 0 ? 1 : 0);
}

std::int64_t frame_bits(std::int64_t payload_bits, const sim::LinkParams& link) {
  std::int64_t headers = 0;
  std::int64_t total = 0;
  if (__builtin_mul_overflow(packets_for(payload_bits, link), link.header_bits_per_packet, &headers) ||
      __builtin_add_overflow(payload_bits, headers, &total))
    throw std::overflow_error("frame bits overflow int64");
  return total;
}

PlacementEstimates estimate_placements(const std::string& component, const TaskWork& work,
                                       const EnergyAccount& robot, const sim::ProcessorParams& robot_processor,
                                       const sim::LinkParams& link, const BaseStation& base) {
  PlacementEstimates out;

  OnboardEstimate& onboard = out.onboard;
  onboard.usages = compute_usages(component, work.compute);
  onboard.energy = robot.price(onboard.usages);
  onboard.latency = compute_time(work.compute, robot_processor);

  OffloadEstimate& offload = out.offload;
  offload.uplink_packets = packets_for(work.input_bits, link);
  offload.downlink_packets = packets_for(work.output_bits, link);
  offload.uplink = radio_tx_usage(frame_bits(work.input_bits, link));
  offload.downlink = radio_rx_usage(frame_bits(work.output_bits, link));
  offload.uplink_energy = robot.price(offload.uplink);
  offload.downlink_energy = robot.price(offload.downlink);
  offload.energy = checked_add(offload.uplink_energy, offload.downlink_energy);
  offload.uplink_bits_on_air = bits_on_air(offload.uplink.count, robot.prices().networking_overhead);
  offload.downlink_bits_on_air = bits_on_air(offload.downlink.count, base.prices.networking_overhead);
  offload.uplink_time = transfer_time(offload.uplink_bits_on_air, link);
  offload.remote_compute_time = compute_time(work.compute, base.processor);
  offload.downlink_time = transfer_time(offload.downlink_bits_on_air, link);
  offload.latency = checked_time_add(
      checked_time_add(offload.uplink_time, offload.remote_compute_time), offload.downlink_time);

  // The base station receives what the robot sent and sends what the robot receives.
  const Usage base_rx = radio_rx_usage(offload.uplink.count);
  const Usage base_tx = radio_tx_usage(offload.downlink.count);
  offload.base_station_energy = checked_add(
      price_all(compute_usages(component, work.compute), base.prices),
      checked_add(price(base_rx, base.prices), price(base_tx, base.prices)));
  return out;
}

std::string_view placement_name(Placement placement) {
  switch (placement) {
    case Placement::onboard: return "onboard";
    case Placement::offload: return "offload";
  }
  throw std::invalid_argument("unknown placement");
}

std::string_view policy_name(PlacementPolicy policy) {
  switch (policy) {
    case PlacementPolicy::onboard: return "onboard";
    case PlacementPolicy::offload: return "offload";
    case PlacementPolicy::adaptive: return "adaptive";
  }
  throw std::invalid_argument("unknown placement policy");
}

std::optional<PlacementPolicy> policy_from_name(std::string_view name) {
  for (PlacementPolicy policy : {PlacementPolicy::onboard, PlacementPolicy::offload, PlacementPolicy::adaptive})
    if (policy_name(policy) == name) return policy;
  return std::nullopt;
}

sim::Problems validate(const AdaptiveRule& rule) {
  sim::Problems problems;
  sim::require_in(problems, "min_battery_fraction", rule.min_battery_fraction, 0.0, 1.0);
  if (rule.deadline && *rule.deadline <= 0)
    problems.push_back("deadline: expected > 0 ns, got " + std::to_string(*rule.deadline));
  return problems;
}

Placement choose_placement(PlacementPolicy policy, const AdaptiveRule& rule,
                           const PlacementConditions& conditions, const PlacementEstimates& estimates) {
  switch (policy) {
    case PlacementPolicy::onboard: return Placement::onboard;
    case PlacementPolicy::offload: return Placement::offload;
    case PlacementPolicy::adaptive: break;
  }
  const bool enough_battery = conditions.battery_fraction > rule.min_battery_fraction;
  const bool in_time = !rule.deadline || estimates.offload.latency <= *rule.deadline;
  const bool cheap_enough = !rule.offload_only_if_cheaper || estimates.offload.energy < estimates.onboard.energy;
  return conditions.link_up && enough_battery && in_time && cheap_enough ? Placement::offload
                                                                          : Placement::onboard;
}

}  // namespace mite::energy
