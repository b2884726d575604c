#pragma once
// Strapdown dead reckoning from an IMU's samples, the "robot's own IMU" source of visual
// odometry's translation scale. Orientation integrates the gyroscope (body rates, one exact
// rotation per sample interval); velocity integrates the specific force rotated into the world
// plus gravity; position integrates velocity (trapezoidal). It starts from a given state (the
// run gives it the robot's true state at its first frame) and from then on sees only the
// samples, so the IMU's noise and bias walk show up as drift, as on a real robot.
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/time.hpp"

namespace mite::navigate {

struct InertialSample {
  sim::Time time = 0;
  Eigen::Vector3d specific_force_m_s2 = Eigen::Vector3d::Zero();  // accelerometer, body frame
  Eigen::Vector3d angular_rate_rad_s = Eigen::Vector3d::Zero();   // gyroscope, body frame
};

struct InertialState {
  sim::Time time = 0;  // of the last sample taken in (or of the start)
  Eigen::Quaterniond world_from_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  // world frame
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    // world frame
  std::uint64_t samples = 0;                               // taken in so far
};

// Multiply-adds one sample costs (`propagate`'s arithmetic, counted by hand): the rotation
// increment and quaternion product, the rotation of the specific force, the two integrations.
inline constexpr std::uint64_t kInertialMacsPerSample = 52;

// Advances `state` to `sample.time` with the sample's readings held over the interval since the
// previous one. A sample not after `state.time` changes nothing.
void propagate(InertialState& state, const InertialSample& sample, const Eigen::Vector3d& gravity_m_s2);

}  // namespace mite::navigate
