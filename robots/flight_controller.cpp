#include "robots/flight_controller.hpp"

#include <algorithm>
#include <cmath>

namespace mite::robots {

sim::Problems AxisGains::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "x", x.validate());
  sim::append_nested(problems, "y", y.validate());
  sim::append_nested(problems, "z", z.validate());
  return problems;
}

sim::Problems FlightControllerParams::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "position", position.validate());
  sim::append_nested(problems, "attitude", attitude.validate());
  sim::append_nested(problems, "rate", rate.validate());
  sim::require_in(problems, "max_tilt_rad", max_tilt_rad, 0.01, 1.5);
  sim::require_above(problems, "max_rate_rad_s", max_rate_rad_s, 0.0);
  sim::require_above(problems, "max_acceleration_m_s2", max_acceleration_m_s2, 0.0);
  return problems;
}

Eigen::Quaterniond attitude_from_thrust_direction(const Eigen::Vector3d& thrust_direction, double yaw_rad) {
  const Eigen::Vector3d z = thrust_direction.normalized();
  const Eigen::Vector3d heading(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  Eigen::Vector3d y = z.cross(heading);
  // Thrust horizontal along the heading cannot happen within max_tilt; guard anyway.
  if (y.norm() < 1e-9) y = z.cross(Eigen::Vector3d::UnitX());
  y.normalize();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return Eigen::Quaterniond(r).normalized();
}

ThrustAndAttitude position_hold(const FlightControllerParams& params, FlightControllerMemory& memory,
                                const FlightState& state, const Eigen::Vector3d& target_m, double yaw_rad,
                                double mass_kg, double gravity_m_s2, double dt_s,
                                const Eigen::Vector3d& target_velocity_m_s,
                                const Eigen::Vector3d& target_acceleration_m_s2) {
  const PidGains* gains[3] = {&params.position.x, &params.position.y, &params.position.z};
  Eigen::Vector3d acceleration;
  for (int i = 0; i < 3; ++i) {
    const double error = target_m[i] - state.position[i];
    const double error_rate = target_velocity_m_s[i] - state.velocity[i];
    const double raw = target_acceleration_m_s2[i] + pid_output(*gains[i], memory.position[i], error, error_rate, dt_s);
    acceleration[i] = std::clamp(raw, -params.max_acceleration_m_s2, params.max_acceleration_m_s2);
  }
  Eigen::Vector3d thrust_direction = acceleration + Eigen::Vector3d(0.0, 0.0, gravity_m_s2);
  thrust_direction.z() = std::max(thrust_direction.z(), 0.1 * gravity_m_s2);
  // Limit the tilt by shrinking the horizontal part.
  const double horizontal = thrust_direction.head<2>().norm();
  const double max_horizontal = thrust_direction.z() * std::tan(params.max_tilt_rad);
  if (horizontal > max_horizontal) thrust_direction.head<2>() *= max_horizontal / horizontal;

  ThrustAndAttitude out;
  out.attitude = attitude_from_thrust_direction(thrust_direction, yaw_rad);
  const Eigen::Vector3d body_z = state.orientation * Eigen::Vector3d::UnitZ();
  out.thrust_n = std::max(0.0, mass_kg * thrust_direction.dot(body_z));
  return out;
}

Eigen::Vector3d attitude_to_rates(const FlightControllerParams& params, FlightControllerMemory& memory,
                                  const FlightState& state, const Eigen::Quaterniond& target, double dt_s) {
  const Eigen::Matrix3d r = state.orientation.toRotationMatrix();
  const Eigen::Matrix3d rd = target.toRotationMatrix();
  const Eigen::Matrix3d skew = rd.transpose() * r - r.transpose() * rd;
  const Eigen::Vector3d error(0.5 * skew(2, 1), 0.5 * skew(0, 2), 0.5 * skew(1, 0));
  const PidGains* gains[3] = {&params.attitude.x, &params.attitude.y, &params.attitude.z};
  Eigen::Vector3d rates;
  for (int i = 0; i < 3; ++i) {
    // The error is "how far R is past Rd", so the setpoint opposes it; its rate is the body rate.
    const double raw = pid_output(*gains[i], memory.attitude[i], -error[i], -state.body_rates[i], dt_s);
    rates[i] = std::clamp(raw, -params.max_rate_rad_s, params.max_rate_rad_s);
  }
  return rates;
}

Eigen::Vector3d rates_to_torques(const FlightControllerParams& params, FlightControllerMemory& memory,
                                 const FlightState& state, const Eigen::Vector3d& target_rates,
                                 const Eigen::Vector3d& inertia_kg_m2, double dt_s) {
  const PidGains* gains[3] = {&params.rate.x, &params.rate.y, &params.rate.z};
  Eigen::Vector3d angular_acceleration;
  for (int i = 0; i < 3; ++i)
    angular_acceleration[i] =
        pid_output_differenced(*gains[i], memory.rate[i], target_rates[i] - state.body_rates[i], dt_s);
  const Eigen::Vector3d momentum = inertia_kg_m2.cwiseProduct(state.body_rates);
  return inertia_kg_m2.cwiseProduct(angular_acceleration) + state.body_rates.cross(momentum);
}

}  // namespace mite::robots
