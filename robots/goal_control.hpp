#pragma once
// Controllers that take a ground-plane goal instead of a script, as plain functions of the
// FEEDBACK state (the robot's estimate, or the truth as an oracle): the robot acts on what it
// believes, so a biased belief moves it by the bias. One function per robot kind:
//   - rig (kinematic): a velocity towards the goal, capped at the cruise speed and slowing in
//     the last position_gain^-1 seconds; a yaw rate towards the wanted heading;
//   - quadrotor: a reference point that moves towards the goal at the cruise speed, never more
//     than leash_m ahead of the feedback position, fed to the position loop (flight_controller's
//     position_hold) with its velocity as feed-forward, like a scripted path; its heading turns
//     towards the wanted one at most max_yaw_rate_rad_s (a camera spun faster loses VO's track);
//   - walker: steering by differential stride: the swing amplitudes of the legs on the inside of
//     the turn shrink and those on the outside grow, in proportion to the heading error; it stands
//     still (legs vertical) once within arrival_radius_m of the goal.
// robots/ does not see autonomy/ or scenarios/: the goal and the feedback are its own plain structs.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robots/walker.hpp"
#include "sim/problems.hpp"

namespace mite::robots {

struct GroundGoal {
  Eigen::Vector2d goal_m{0, 0};    // world x, y
  double speed_m_s = 0.2;          // cruise speed (the rig and the quadrotor; a walker walks at its gait's pace)
  std::optional<double> yaw_rad;   // heading to hold; none: face the direction of travel
};

struct GoalFeedback {
  Eigen::Vector3d position_m{0, 0, 0};
  Eigen::Vector3d velocity_m_s{0, 0, 0};
  Eigen::Quaterniond world_from_body = Eigen::Quaterniond::Identity();
};

struct GoalControlParams {
  double arrival_radius_m = 0.01;     // closer than this the goal is reached: no turn to face travel
  double position_gain_per_s = 2.0;   // rig: speed = min(cruise, gain x distance)
  double yaw_gain_per_s = 3.0;        // rig: yaw rate = gain x heading error
  double max_yaw_rate_rad_s = 2.0;    // rig and quadrotor: at most
  double leash_m = 0.15;              // quadrotor: how far the reference may run ahead
  double turn_gain_per_rad = 1.5;     // walker: turn = gain x heading error, in [-1, 1]
  double max_stride_scale = 1.5;      // walker: an outside leg's swing amplitude at most this x its gait's

  sim::Problems validate() const;
};

// The heading (yaw about world z) of the body's x axis, in (-pi, pi].
double yaw_of(const Eigen::Quaterniond& world_from_body);
// `angle` wrapped into (-pi, pi].
double wrap_angle(double angle_rad);

// --- rig -------------------------------------------------------------------------------------
struct KinematicTwist {
  Eigen::Vector3d linear_m_s{0, 0, 0};  // world frame
  double yaw_rate_rad_s = 0.0;          // about world z
};
// Towards `goal` in the ground plane, back to `height_m` in z (at the position gain).
KinematicTwist rig_twist(const GoalControlParams& params, const GroundGoal& goal, const GoalFeedback& feedback,
                         double height_m);

// --- quadrotor -------------------------------------------------------------------------------
struct FlightReference {
  Eigen::Vector3d position_m{0, 0, 0};
  Eigen::Vector3d velocity_m_s{0, 0, 0};  // feed-forward for the position loop
  double yaw_rad = 0.0;
};
// The reference one step of `dt_s` later: `previous` moved towards the goal (at `height_m`) by
// at most speed x dt, and not at all while it is leash_m or more ahead of the feedback position.
// Its yaw turns towards the goal's, or the direction it moves in, by at most max_yaw_rate_rad_s x
// dt; at rest it keeps the previous one.
FlightReference advance_reference(const GoalControlParams& params, const FlightReference& previous,
                                  const GroundGoal& goal, const GoalFeedback& feedback, double height_m, double dt_s);

// --- walker ----------------------------------------------------------------------------------
struct WalkerSteering {
  bool stand = false;  // arrived: legs vertical, no gait
  double turn = 0.0;   // in [-1, 1]; > 0 turns left (counter-clockwise seen from above)
};
// Heading towards the goal (a walker walks forwards: the goal's yaw_rad is not used).
WalkerSteering walker_steering(const GoalControlParams& params, const GroundGoal& goal, const GoalFeedback& feedback);
// `base` with the swing amplitudes scaled by (1 + turn) on the right legs and (1 - turn) on the
// left ones (a left turn: the right legs stride longer), each scale capped at max_stride_scale.
std::vector<LegGait> steered_gait(const GoalControlParams& params, const std::vector<LegGait>& base, double turn);

}  // namespace mite::robots
