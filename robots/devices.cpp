#include "robots/devices.hpp"

namespace mite::robots {

std::string_view kind_name(RobotKind kind) {
  switch (kind) {
    case RobotKind::walker: return "walker";
    case RobotKind::quadrotor: return "quadrotor";
    case RobotKind::rig: return "rig";
  }
  return "unknown";
}

std::optional<RobotKind> kind_from_name(std::string_view name) {
  for (RobotKind kind : {RobotKind::walker, RobotKind::quadrotor, RobotKind::rig})
    if (kind_name(kind) == name) return kind;
  return std::nullopt;
}

sim::Problems DeviceParams::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "processor", processor.validate());
  sim::append_nested(problems, "radio", radio.validate());
  if (!(battery_capacity_j > 0.0 && battery_capacity_j < 9000.0))
    problems.push_back("battery/capacity_j: expected a number in (0, 9000), got " + sim::format_number(battery_capacity_j));
  sim::append_nested(problems, "imu", imu.validate());
  sim::append_nested(problems, "camera", camera.validate());
  if (!(actuator_efficiency > 0.0 && actuator_efficiency <= 1.0))
    problems.push_back("actuator_efficiency: expected a number in (0, 1], got " + sim::format_number(actuator_efficiency));
  return problems;
}

DeviceParams default_devices(RobotKind kind) {
  DeviceParams d;
  // Crazyflie 2.x: STM32F405, a 168 MHz Cortex-M4 doing one MAC per cycle (the quadrotor's and
  // the rig's).
  d.processor = sim::ProcessorParams{1.68e8, 1.68e8};
  switch (kind) {
    case RobotKind::walker:
      // Assumption: a 5 MHz Cortex-M0-class core taking two cycles per MAC.
      d.processor = sim::ProcessorParams{2.5e6, 2.5e6};
      d.battery_capacity_j = 10.0;  // assumption: ~0.75 mAh at 3.7 V, a sub-gram cell
      d.actuator_efficiency = 0.05;  // assumption: piezo bimorphs and their drive electronics
      d.camera.position_m = Eigen::Vector3d(0.0225, 0.0, 0.0025);  // front top edge of the chassis
      break;
    case RobotKind::quadrotor:
      d.camera.position_m = Eigen::Vector3d(0.015, 0.0, 0.0);  // front of the main board; assumption
      break;
    case RobotKind::rig:
      d.actuator_efficiency = 1.0;
      break;
  }
  return d;
}

}  // namespace mite::robots
