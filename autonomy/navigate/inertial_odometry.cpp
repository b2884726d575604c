#include "autonomy/navigate/inertial_odometry.hpp"

namespace mite::navigate {

void propagate(InertialState& state, const InertialSample& sample, const Eigen::Vector3d& gravity_m_s2) {
  if (sample.time <= state.time) return;
  const double dt = sim::to_seconds(sample.time - state.time);
  // The acceleration uses the orientation at the start of the interval, like the reading it
  // comes from; the rotation over the interval is the exact one of a constant body rate.
  const Eigen::Vector3d acceleration = state.world_from_body * sample.specific_force_m_s2 + gravity_m_s2;
  const double angle = sample.angular_rate_rad_s.norm() * dt;
  if (angle > 0.0) {
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(angle, sample.angular_rate_rad_s.normalized()));
    state.world_from_body = (state.world_from_body * turn).normalized();
  }
  const Eigen::Vector3d previous_velocity = state.velocity_m_s;
  state.velocity_m_s += acceleration * dt;
  state.position_m += 0.5 * (previous_velocity + state.velocity_m_s) * dt;
  state.time = sample.time;
  ++state.samples;
}

}  // namespace mite::navigate
