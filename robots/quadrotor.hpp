#pragma once
// A quadrotor in the world: one rigid body with the airframe's mass and inertia, pushed by the
// lagged thrusts of four rotors (World::add_force/add_torque before each step). It is commanded
// per rotor or through the cascaded flight controller (rates, attitude or position hold).
//
// Driving: before each physics step the runner calls apply_controls(now), which runs the
// controller for the active command, advances the motor lag by one dt and applies the wrench;
// after the step, after_step() adds each rotor's induced power x dt to its work.
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "robots/actuator_work.hpp"
#include "robots/flight_controller.hpp"
#include "sim/problems.hpp"
#include "robots/quadrotor_airframe.hpp"
#include "robots/waypoint_path.hpp"
#include "sim/world.hpp"

namespace mite::robots {

struct QuadrotorParams {
  std::string name = "quadrotor";
  QuadrotorAirframe airframe;
  FlightControllerParams controller;
  Eigen::Vector3d start_position_m{0.0, 0.0, 0.5};
  double start_yaw_rad = 0.0;
  Eigen::Vector3d start_velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_body_rates_rad_s = Eigen::Vector3d::Zero();
  double surface_friction = 0.8;

  sim::Problems validate() const;  // airframe/..., controller/...
};

struct MotorCommand {
  RotorThrusts thrusts_n{};
};
struct RateCommand {
  Eigen::Vector3d body_rates_rad_s = Eigen::Vector3d::Zero();
  double thrust_n = 0.0;
};
struct AttitudeCommand {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  // Z-Y-X Euler angles
  double thrust_n = 0.0;
};
struct PositionCommand {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  // the target's, fed forward (zero: hold it at rest)
};
// The position and velocity the position loop acts on, in place of the body's true ones (a
// state estimate). The attitude and rate loops keep the body's own orientation and rates, as an
// on-board IMU gives them.
struct PositionFeedback {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
};
// Fly a scripted path: at each step the position controller is given the path's position,
// velocity, acceleration and heading (yaw; the path's pitch and roll are ignored: a quadrotor tilts to
// accelerate) at that time, so the vehicle follows it with its own dynamics and lag.
struct PathCommand {
  WaypointPath path;
};
using FlightCommand = std::variant<MotorCommand, RateCommand, AttitudeCommand, PositionCommand, PathCommand>;

struct QuadrotorState {
  sim::BodyState body;
  RotorThrusts thrusts_n{};          // actual (lagged) thrusts during the last step
  RotorThrusts commanded_thrusts_n{};
  std::array<double, kRotors> rotor_speeds_rad_s{};
};

class Quadrotor {
 public:
  // Adds the body to `world`, which must outlive it. The initial command holds position at the
  // start position and heading. Throws std::invalid_argument with the problems of validate().
  Quadrotor(sim::World& world, const QuadrotorParams& params);

  // Throws std::invalid_argument for non-finite values or negative motor thrusts.
  void command(const FlightCommand& command);
  const FlightCommand& current_command() const { return command_; }
  // From the next step on, the position loop acts on `feedback` (none: the true state, the
  // default). Throws sim::NumericDivergence for a non-finite feedback.
  void set_position_feedback(const std::optional<PositionFeedback>& feedback);

  void apply_controls(sim::Time now);
  void after_step();

  // Rotors off (no thrust, no work from now on). Permanent.
  void disable();
  bool disabled() const { return disabled_; }

  const QuadrotorParams& params() const { return params_; }
  sim::BodyIndex body() const { return body_; }
  QuadrotorState state() const;
  // Components "rotor0".."rotor3": ideal induced (momentum-theory) work.
  std::vector<ActuatorWork> actuator_work() const;
  double total_work_j() const;

 private:
  FlightState flight_state() const;

  sim::World& world_;
  QuadrotorParams params_;
  sim::BodyIndex body_;
  FlightCommand command_;
  std::optional<PositionFeedback> position_feedback_;
  FlightControllerMemory memory_;
  RotorThrusts commanded_{};
  RotorThrusts thrusts_{};
  std::array<double, kRotors> work_j_{};
  bool disabled_ = false;
};

}  // namespace mite::robots
