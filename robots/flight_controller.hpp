#pragma once
// The quadrotor's cascaded flight controller, as plain functions of the measured state:
//   position hold (PID on position, derivative on velocity) -> desired thrust vector
//   -> attitude (P/PID on the geometric attitude error, Lee et al. 2010) -> body rates
//   -> rate PID -> body torques (times the inertia) -> motor thrusts (the mixer lives with the
//   airframe, quadrotor_airframe.hpp).
// Gains are parameters; the defaults were tuned on the Crazyflie defaults of QuadrotorParams
// with a 30 ms motor lag (docs/ROBOTS.md).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robots/pid.hpp"
#include "sim/problems.hpp"

namespace mite::robots {

struct AxisGains {
  PidGains x, y, z;  // roll, pitch, yaw for the attitude and rate loops

  sim::Problems validate() const;  // fields x/kp, ..., z/integral_limit
};

struct FlightControllerParams {
  // Position loop: output is desired acceleration in m/s^2.
  AxisGains position{{2.0, 0.0, 2.5, 1.0}, {2.0, 0.0, 2.5, 1.0}, {5.0, 2.0, 4.0, 2.0}};
  // Attitude loop: output is a body-rate setpoint in rad/s.
  AxisGains attitude{{8.0, 0.0, 0.0, 1.0}, {8.0, 0.0, 0.0, 1.0}, {4.0, 0.0, 0.0, 1.0}};
  // Rate loop: output is an angular acceleration in rad/s^2 (torque = inertia x output).
  AxisGains rate{{25.0, 5.0, 0.0, 20.0}, {25.0, 5.0, 0.0, 20.0}, {12.0, 2.0, 0.0, 10.0}};
  double max_tilt_rad = 0.5;        // the position loop never asks for more tilt than this
  double max_rate_rad_s = 10.0;     // body-rate setpoints are clamped to this
  double max_acceleration_m_s2 = 5.0;  // per axis, from the position loop

  sim::Problems validate() const;
};

struct FlightControllerMemory {
  PidMemory position[3];
  PidMemory attitude[3];
  PidMemory rate[3];
};

// The measured state the controller sees: the body's true state, except that a quadrotor given
// a position feedback (Quadrotor::set_position_feedback, a state estimate) puts that feedback's
// position and velocity here for the position loop.
struct FlightState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world from body
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();             // in the body frame
};

struct ThrustAndAttitude {
  double thrust_n = 0.0;
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // desired world from body
};

// The attitude whose body z axis points along `thrust_direction` (need not be unit length,
// must not be zero) with heading `yaw_rad`.
Eigen::Quaterniond attitude_from_thrust_direction(const Eigen::Vector3d& thrust_direction, double yaw_rad);

// Position control: the collective thrust and attitude that drive the vehicle to `target_m`,
// which moves at `target_velocity_m_s` with `target_acceleration_m_s2` (both zero: hold it at
// rest). The derivative term acts on the velocity error and the target's acceleration is fed
// forward, so a moving target is followed instead of chased from behind.
ThrustAndAttitude position_hold(const FlightControllerParams& params, FlightControllerMemory& memory,
                                const FlightState& state, const Eigen::Vector3d& target_m, double yaw_rad,
                                double mass_kg, double gravity_m_s2, double dt_s,
                                const Eigen::Vector3d& target_velocity_m_s = Eigen::Vector3d::Zero(),
                                const Eigen::Vector3d& target_acceleration_m_s2 = Eigen::Vector3d::Zero());

// Body-rate setpoint from the attitude error e_R = vee(Rd^T R - R^T Rd) / 2, clamped.
Eigen::Vector3d attitude_to_rates(const FlightControllerParams& params, FlightControllerMemory& memory,
                                  const FlightState& state, const Eigen::Quaterniond& target, double dt_s);

// Body torques that bring the body rates to `target_rates`: I * PID(rate error) + w x I w.
Eigen::Vector3d rates_to_torques(const FlightControllerParams& params, FlightControllerMemory& memory,
                                 const FlightState& state, const Eigen::Vector3d& target_rates,
                                 const Eigen::Vector3d& inertia_kg_m2, double dt_s);

}  // namespace mite::robots
