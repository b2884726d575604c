#pragma once
// A Crazyflie 2.x-class quadrotor airframe as plain numbers and the math on them: where the
// rotors are, how thrusts become a wrench (and back: the mixer), the motors' first-order lag,
// and the ideal induced power of a rotor by momentum theory. Sources in docs/ROBOTS.md.
//
// Body frame: +x forward, +y left, +z up (thrust). X configuration, rotors numbered from the
// front right counter-clockwise seen from above: 0 front right (+x, -y), 1 front left,
// 2 rear left, 3 rear right. Rotors 0 and 2 spin counter-clockwise seen from above, 1 and 3
// clockwise; a rotor's reaction torque on the body opposes its spin.
#include <array>

#include <Eigen/Core>

#include "sim/problems.hpp"

namespace mite::robots {

inline constexpr int kRotors = 4;
using RotorThrusts = std::array<double, kRotors>;  // N, per rotor

struct QuadrotorAirframe {
  double mass_kg = 0.027;                                   // Bitcraze: 27 g take-off weight
  double arm_length_m = 0.046;                              // centre to rotor axis (Förster 2015)
  Eigen::Vector3d inertia_kg_m2{16.6e-6, 16.6e-6, 29.3e-6};  // principal (Förster 2015)
  Eigen::Vector3d frame_size_m{0.092, 0.092, 0.029};        // collision box (Bitcraze 92x92x29 mm)
  double thrust_coefficient_n_s2 = 2.2e-8;  // T = k omega^2, omega in rad/s (for rotor speed)
  double torque_per_thrust_m = 0.005964552;  // reaction torque / thrust (Förster 2015)
  double max_thrust_per_rotor_n = 0.15;      // assumption: thrust-to-weight ~2.3
  double motor_time_constant_s = 0.03;       // first-order lag; assumption
  double rotor_radius_m = 0.0235;            // 47 mm propellers
  double air_density_kg_m3 = 1.225;          // ISA sea level

  sim::Problems validate() const;
};

// Position of rotor `i` in the body frame (z = 0).
Eigen::Vector3d rotor_position(const QuadrotorAirframe& airframe, int i);
// +1 counter-clockwise seen from above, -1 clockwise.
double rotor_spin(int i);

struct Wrench {
  double thrust_n = 0.0;                              // along body +z
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();  // body frame
};

Wrench wrench_from_thrusts(const QuadrotorAirframe& airframe, const RotorThrusts& thrusts);

// The rotor thrusts that produce `wrench`, each clamped to [0, max_thrust_per_rotor_n]. When
// clamping is needed the yaw torque is given up first, then each thrust is clamped.
RotorThrusts mix(const QuadrotorAirframe& airframe, const Wrench& wrench);

// One step of the first-order motor lag, exact for a command held over dt:
// thrust + (command - thrust) (1 - exp(-dt / tau)).
double lagged_thrust(double thrust_n, double command_n, double dt_s, double time_constant_s);

// Ideal induced power of a hovering rotor (momentum theory): T^1.5 / sqrt(2 rho A).
double induced_power_w(const QuadrotorAirframe& airframe, double thrust_n);

// Rotor speed sqrt(T / k) in rad/s.
double rotor_speed_rad_s(const QuadrotorAirframe& airframe, double thrust_n);

}  // namespace mite::robots
