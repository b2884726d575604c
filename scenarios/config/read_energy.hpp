#pragma once
// Scenario keys of the energy model: a robot's prices, battery, processor and
// offloadable tasks, and the base station. Each reader validates types and ranges with JSON
// paths, then applies energy/'s own validate() to what it built.
#include <optional>
#include <vector>

#include "energy/account.hpp"
#include "energy/cost_model.hpp"
#include "energy/placement.hpp"
#include "scenarios/config/config.hpp"
#include "scenarios/config/read_cards.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

// `defaults`: the values of keys not given (a robot kind's actuator efficiency, else energy/'s).
energy::CostModel read_prices(ObjectReader prices, Problems& problems, const energy::CostModel& defaults = {});
std::optional<energy::BatteryParams> read_battery(ObjectReader battery, Problems& problems);
// A robot's processor when the scenario gives none (an assumption, see docs/SCENARIOS.md).
sim::ProcessorParams default_robot_processor();
sim::ProcessorParams read_processor(ObjectReader processor, const sim::ProcessorParams& fallback, Problems& problems);
// `camera` is the robot's camera, if any (frame-driven tasks need one); `files` resolves
// relative file names (SLIPD masks).
// `loaded`: the classifier weights the scenario has read so far (read_cards.hpp).
std::vector<TaskConfig> read_tasks(ArrayReader tasks, const std::optional<CameraSetup>& camera, InputFiles& files,
                                   LoadedClassifiers& loaded, Problems& problems);
// `shared_channel` receives /base_station/channel/shared.
energy::BaseStation read_base_station(ObjectReader base, bool& shared_channel, Problems& problems);
// The keys of a `visual_odometry` task (in the task object `task`).
VisualOdometryConfig read_visual_odometry(ObjectReader& task, const std::optional<CameraSetup>& camera,
                                          InputFiles& files, Problems& problems);

}  // namespace mite::scenarios
