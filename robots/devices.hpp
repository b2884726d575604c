#pragma once
// The devices a robot carries, with per-kind defaults and their sources (docs/ROBOTS.md).
// The processor and radio link rates are the kernel's plain data (sim/device_params.hpp), which
// energy/ turns into time for placement estimates; the battery is only its capacity here: energy/
// models its charge and exact depletion (energy::EnergyAccount over energy::BatteryParams).
#include <optional>
#include <string_view>

#include "robots/camera_mount.hpp"
#include "robots/imu.hpp"
#include "sim/problems.hpp"
#include "robots/radio.hpp"
#include "sim/device_params.hpp"

namespace mite::robots {

enum class RobotKind { walker, quadrotor, rig };

std::string_view kind_name(RobotKind kind);
std::optional<RobotKind> kind_from_name(std::string_view name);

struct DeviceParams {
  sim::ProcessorParams processor;
  RadioParams radio;
  // Usable energy when full, in (0, 9000) J: energy/'s femtojoule ledger holds up to 9223 J. The
  // per-kind value of energy::BatteryParams::capacity_j, as actuator_efficiency below is of a
  // price.
  double battery_capacity_j = 3330.0;
  ImuParams imu;
  CameraMount camera;
  // Mechanical work delivered per joule drawn by the actuators and their drivers: a property
  // of the drive train, not a price. It is the per-kind value of energy/'s
  // CostModel::actuator_efficiency, whose own default is a neutral 1.
  double actuator_efficiency = 0.13;

  sim::Problems validate() const;  // processor/..., radio/..., battery/capacity_j, imu/..., camera/..., actuator_efficiency
};

// Defaults of each kind:
//   walker:    SCuM-class single-chip mote processor, 10 J battery, piezo drive efficiency
//              0.05 (assumptions), camera at the front of the chassis, level;
//   quadrotor: Crazyflie 2.x: STM32F405 (168 MHz Cortex-M4, one MAC per cycle), 250 mAh x
//              3.7 V LiPo = 3330 J, efficiency 0.13 (ideal hover power over the power its
//              7-minute flight time implies), camera at the front, level;
//   rig:       the quadrotor's processor and battery, camera at the carrier's origin; it has
//              no actuators (efficiency 1, never used).
DeviceParams default_devices(RobotKind kind);

}  // namespace mite::robots
