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
QuadrotorConfig read_quadrotor(ObjectReader& robot, const std::string& name, Problems& problems);
robots::RigParams read_rig(ObjectReader& robot, const std::string& name, Problems& problems);

robots::RadioParams read_radio(ObjectReader radio, Problems& problems);
std::optional<ImuConfig> read_imu(ObjectReader imu, bool enabled_by_default, Problems& problems);

}  // namespace mite::scenarios
