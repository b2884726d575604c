#pragma once
// Attitude PID gains (roll, pitch, yaw) as a vector Bayesian optimisation can search inside
// AttitudePidSearchSpace. The controller itself runs in robots/ on the same sim::PidGains; the
// search covers kp, ki, kd and leaves the integrator limit at its default (the scenario layer
// copies the three searched gains onto the robot's own, keeping its limit).
#include <Eigen/Dense>

#include "autonomy/locomote/box.hpp"
#include "sim/device_params.hpp"
#include "sim/problems.hpp"

namespace mite::locomote {

using sim::PidGains;

struct AttitudePidGains {
  PidGains roll;
  PidGains pitch;
  PidGains yaw;

  sim::Problems validate() const;  // fields named roll/kp, pitch/ki, ...
};

// Bounds of the searched gains. With shared_roll_pitch (a symmetric airframe) roll and pitch use
// one gain triple: vector order kp, ki, kd (roll = pitch), then yaw kp, ki, kd. Otherwise roll,
// pitch, yaw triples in that order.
struct AttitudePidSearchSpace {
  bool shared_roll_pitch = true;
  PidGains min_gains{0.0, 0.0, 0.0};
  PidGains max_gains{10.0, 5.0, 1.0};
  PidGains min_yaw_gains{0.0, 0.0, 0.0};
  PidGains max_yaw_gains{5.0, 2.0, 0.5};

  sim::Problems validate() const;
  Eigen::Index dimensions() const { return shared_roll_pitch ? 6 : 9; }
  Box bounds() const;
  // Throws std::invalid_argument if shared_roll_pitch and the roll and pitch gains differ.
  Eigen::VectorXd to_vector(const AttitudePidGains& gains) const;
  // Throws std::invalid_argument if the vector has the wrong size.
  AttitudePidGains from_vector(const Eigen::VectorXd& parameters) const;
};

}  // namespace mite::locomote
