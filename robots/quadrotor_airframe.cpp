#include "robots/quadrotor_airframe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/LU>

namespace mite::robots {

sim::Problems QuadrotorAirframe::validate() const {
  sim::Problems problems;
  sim::require_in(problems, "mass_kg", mass_kg, 1e-4, 100.0);
  sim::require_in(problems, "arm_length_m", arm_length_m, 1e-3, 10.0);
  for (int i = 0; i < 3; ++i) {
    sim::require_in(problems, "inertia_kg_m2/" + std::to_string(i), inertia_kg_m2[i], 1e-12, 100.0);
    sim::require_in(problems, "frame_size_m/" + std::to_string(i), frame_size_m[i], 1e-4, 10.0);
  }
  sim::require_above(problems, "thrust_coefficient_n_s2", thrust_coefficient_n_s2, 0.0);
  sim::require_in(problems, "torque_per_thrust_m", torque_per_thrust_m, 0.0, 1.0);
  sim::require_above(problems, "max_thrust_per_rotor_n", max_thrust_per_rotor_n, 0.0);
  sim::require_in(problems, "motor_time_constant_s", motor_time_constant_s, 0.0, 10.0);
  sim::require_in(problems, "rotor_radius_m", rotor_radius_m, 1e-4, 10.0);
  sim::require_above(problems, "air_density_kg_m3", air_density_kg_m3, 0.0);
  return problems;
}

Eigen::Vector3d rotor_position(const QuadrotorAirframe& airframe, int i) {
  const double azimuth = -0.25 * std::numbers::pi + 0.5 * std::numbers::pi * i;
  return airframe.arm_length_m * Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0.0);
}

double rotor_spin(int i) { return i % 2 == 0 ? 1.0 : -1.0; }

namespace {
// Rows: thrust, torque x, y, z; columns: rotors.
Eigen::Matrix4d allocation(const QuadrotorAirframe& airframe) {
  Eigen::Matrix4d a;
  for (int i = 0; i < kRotors; ++i) {
    const Eigen::Vector3d r = rotor_position(airframe, i);
    a(0, i) = 1.0;
    a(1, i) = r.y();   // (r x T z).x
    a(2, i) = -r.x();  // (r x T z).y
    a(3, i) = -rotor_spin(i) * airframe.torque_per_thrust_m;
  }
  return a;
}

RotorThrusts solve(const Eigen::Matrix4d& a, const Eigen::Vector4d& wrench) {
  const Eigen::Vector4d t = a.partialPivLu().solve(wrench);
  return {t[0], t[1], t[2], t[3]};
}

bool within(const RotorThrusts& t, double max) {
  return std::all_of(t.begin(), t.end(), [&](double x) { return x >= 0.0 && x <= max; });
}
}  // namespace

Wrench wrench_from_thrusts(const QuadrotorAirframe& airframe, const RotorThrusts& thrusts) {
  const Eigen::Vector4d w = allocation(airframe) * Eigen::Vector4d(thrusts[0], thrusts[1], thrusts[2], thrusts[3]);
  return Wrench{w[0], w.tail<3>()};
}

RotorThrusts mix(const QuadrotorAirframe& airframe, const Wrench& wrench) {
  const Eigen::Matrix4d a = allocation(airframe);
  const double max = airframe.max_thrust_per_rotor_n;
  Eigen::Vector4d w(wrench.thrust_n, wrench.torque_nm.x(), wrench.torque_nm.y(), wrench.torque_nm.z());
  RotorThrusts t = solve(a, w);
  if (!within(t, max)) {
    w[3] = 0.0;  // attitude over heading
    t = solve(a, w);
  }
  for (double& x : t) x = std::clamp(x, 0.0, max);
  return t;
}

double lagged_thrust(double thrust_n, double command_n, double dt_s, double time_constant_s) {
  if (time_constant_s <= 0.0) return command_n;
  return thrust_n + (command_n - thrust_n) * -std::expm1(-dt_s / time_constant_s);
}

double induced_power_w(const QuadrotorAirframe& airframe, double thrust_n) {
  const double disc_area = std::numbers::pi * airframe.rotor_radius_m * airframe.rotor_radius_m;
  const double t = std::max(0.0, thrust_n);
  return t * std::sqrt(t) / std::sqrt(2.0 * airframe.air_density_kg_m3 * disc_area);
}

double rotor_speed_rad_s(const QuadrotorAirframe& airframe, double thrust_n) {
  return std::sqrt(std::max(0.0, thrust_n) / airframe.thrust_coefficient_n_s2);
}

}  // namespace mite::robots
