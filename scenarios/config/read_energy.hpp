#pragma once
// Scenario keys of the energy model: a robot's prices, battery and processor, and the base
// station. Each reader validates types and ranges with JSON paths, then applies energy/'s own
// validate() to what it built.
#include <optional>

#include "energy/account.hpp"
#include "energy/cost_model.hpp"
#include "energy/placement.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

// `defaults`: the values of keys not given (a robot kind's actuator efficiency, else energy/'s).
energy::CostModel read_prices(ObjectReader prices, Problems& problems, const energy::CostModel& defaults = {});
std::optional<energy::BatteryParams> read_battery(ObjectReader battery, Problems& problems);
// A robot's processor when the scenario gives none (an assumption, see docs/SCENARIOS.md).
sim::ProcessorParams default_robot_processor();
sim::ProcessorParams read_processor(ObjectReader processor, const sim::ProcessorParams& fallback, Problems& problems);
// `shared_channel` receives /base_station/channel/shared.
energy::BaseStation read_base_station(ObjectReader base, bool& shared_channel, Problems& problems);

}  // namespace mite::scenarios
