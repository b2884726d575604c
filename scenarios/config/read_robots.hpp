#pragma once
// Scenario keys of the robot kinds (walker, quadrotor, rig) and of the devices every robot
// carries (radio, IMU). Types and ranges are checked with JSON paths, then robots/' own
// validate() is applied to what was built.
#include "robots/devices.hpp"
#include "robots/quadrotor.hpp"
#include "robots/rig.hpp"
#include "robots/walker.hpp"
#include "scenarios/config/config.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

// `robot` is the /robots/N object; the kind's own keys are read from it and its sub-objects.
robots::WalkerParams read_walker(ObjectReader& robot, const std::string& name, Problems& problems);
// In mission control a quadrotor takes no `command` (the mission commands it), and a rig no
// `waypoints` (it starts at `position_m`, heading `yaw_deg`).
QuadrotorConfig read_quadrotor(ObjectReader& robot, const std::string& name, Problems& problems,
                               ControlMode control = ControlMode::script);
robots::RigParams read_rig(ObjectReader& robot, const std::string& name, Problems& problems,
                           ControlMode control = ControlMode::script);
// /robots/N/control of a walker, quadrotor or rig: "script" (the default) or "mission".
ControlMode read_control(ObjectReader& robot);

robots::RadioParams read_radio(ObjectReader radio, Problems& problems);
std::optional<ImuConfig> read_imu(ObjectReader imu, bool enabled_by_default, Problems& problems);
// /robots/N/altimeter: off unless enabled.
std::optional<robots::AltimeterParams> read_altimeter(ObjectReader altimeter, Problems& problems);

}  // namespace mite::scenarios
