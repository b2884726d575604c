#pragma once
// Placement accounting: what one invocation of an offloadable task costs the robot, and how
// long its result takes, when it runs on board versus on the base station. Both are computed
// for every invocation, so one run can report what the other placement would have cost. The
// runner schedules the events (compute done, uplink done, reply received) from these numbers.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "energy/account.hpp"
#include "energy/cost_model.hpp"
#include "energy/usage.hpp"
#include "energy/units.hpp"
#include "sim/problems.hpp"
#include "sim/device_params.hpp"
#include "sim/time.hpp"

namespace mite::energy {

// The node that computes offloaded work. Its energy is reported, never charged to a robot.
// Processor and link rates are the kernel's plain data (sim/device_params.hpp), shared with robots/.
struct BaseStation {
  sim::ProcessorParams processor;
  CostModel prices;  // its own prices for MACs and radio bits
};

// Problems of the processor and prices, prefixed "processor/" and "prices/".
sim::Problems validate(const BaseStation& base);

// Packets needed for `payload_bits`: ceil(payload / payload_bits_per_packet); 0 for 0 bits.
std::int64_t packets_for(std::int64_t payload_bits, const sim::LinkParams& link);
// Payload plus the header bits of every packet: the bits a radio hands to the air.
std::int64_t frame_bits(std::int64_t payload_bits, const sim::LinkParams& link);

// One invocation of a task: its compute work and the bits of its input and of its result.
struct TaskWork {
  sim::OpCounts compute;
  std::int64_t input_bits = 0;
  std::int64_t output_bits = 0;
};

struct OnboardEstimate {
  std::vector<Usage> usages;  // compute/<component> rows, to charge when the work starts
  Femtojoules energy = 0;     // their price
  sim::Time latency = 0;      // MACs / MAC rate + (element-wise ops + comparisons) / op rate
};

struct OffloadEstimate {
  Usage uplink;    // radio/tx: frame bits of the input, charged when sending starts
  Usage downlink;  // radio/rx: frame bits of the result, charged when it arrives
  Femtojoules uplink_energy = 0;
  Femtojoules downlink_energy = 0;
  Femtojoules energy = 0;  // robot's total: uplink + downlink
  std::int64_t uplink_packets = 0;
  std::int64_t downlink_packets = 0;
  std::int64_t uplink_bits_on_air = 0;    // frame bits x the robot's networking overhead
  std::int64_t downlink_bits_on_air = 0;  // frame bits x the base station's overhead
  sim::Time uplink_time = 0;              // uplink bits on air / bitrate (+ latency if sent)
  sim::Time remote_compute_time = 0;
  sim::Time downlink_time = 0;            // downlink bits on air / bitrate (+ latency if sent)
  sim::Time latency = 0;                  // uplink + remote compute + downlink
  Femtojoules base_station_energy = 0;    // its compute + receiving the input + sending the result
};

struct PlacementEstimates {
  OnboardEstimate onboard;
  OffloadEstimate offload;
};

// Both placements of one invocation of `work`, compute booked under compute/<component>. The
// robot's side is priced by its account (EnergyAccount::price), the function its charges are
// booked by, so what a placement is estimated to cost is what charging it books.
// Sent bits pay the sender's networking overhead, in energy and in air time; received bits are
// priced as the frame bits that carry them. A direction that carries no bits takes no time.
PlacementEstimates estimate_placements(const std::string& component, const TaskWork& work,
                                       const EnergyAccount& robot, const sim::ProcessorParams& robot_processor,
                                       const sim::LinkParams& link, const BaseStation& base);

enum class PlacementPolicy { onboard, offload, adaptive };
enum class Placement { onboard, offload };

std::string_view placement_name(Placement placement);
std::string_view policy_name(PlacementPolicy policy);
std::optional<PlacementPolicy> policy_from_name(std::string_view name);

// The adaptive rule: offload while the link is up AND the battery fraction is strictly above
// min_battery_fraction AND (without a deadline, or) the offload latency is within the deadline
// AND, if offload_only_if_cheaper, offloading costs the robot less energy; else on board.
// Rationale: the base station's bigger compute is worth radio energy while energy is plentiful;
// near empty, the robot keeps its energy for itself.
struct AdaptiveRule {
  double min_battery_fraction = 0.2;    // in [0, 1]; assumption
  std::optional<sim::Time> deadline;    // > 0 if set: the latest acceptable offload latency
  bool offload_only_if_cheaper = false;
};
sim::Problems validate(const AdaptiveRule& rule);

// What the robot knows when it decides.
struct PlacementConditions {
  double battery_fraction = 1.0;  // EnergyAccount::battery_fraction()
  bool link_up = true;
};

// `onboard` and `offload` policies return themselves; `adaptive` applies `rule`.
Placement choose_placement(PlacementPolicy policy, const AdaptiveRule& rule,
                           const PlacementConditions& conditions, const PlacementEstimates& estimates);

}  // namespace mite::energy
