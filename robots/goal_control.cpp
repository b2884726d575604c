#include "robots/goal_control.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mite::robots {
namespace {

// The heading to turn to: the goal's, else the direction of travel, else (arrived) none.
std::optional<double> wanted_yaw(const GoalControlParams& params, const GroundGoal& goal, const Eigen::Vector2d& to_goal) {
  if (goal.yaw_rad) return goal.yaw_rad;
  if (to_goal.norm() <= params.arrival_radius_m) return std::nullopt;
  return std::atan2(to_goal.y(), to_goal.x());
}

}  // namespace

sim::Problems GoalControlParams::validate() const {
  sim::Problems problems;
  sim::require_non_negative(problems, "arrival_radius_m", arrival_radius_m);
  sim::require_positive(problems, "position_gain_per_s", position_gain_per_s);
  sim::require_non_negative(problems, "yaw_gain_per_s", yaw_gain_per_s);
  sim::require_non_negative(problems, "max_yaw_rate_rad_s", max_yaw_rate_rad_s);
  sim::require_positive(problems, "leash_m", leash_m);
  sim::require_non_negative(problems, "turn_gain_per_rad", turn_gain_per_rad);
  sim::require_in(problems, "max_stride_scale", max_stride_scale, 1.0, 2.0);
  return problems;
}

double wrap_angle(double angle_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::remainder(angle_rad, kTwoPi);  // in [-pi, pi]
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

double yaw_of(const Eigen::Quaterniond& world_from_body) {
  const Eigen::Vector3d forward = world_from_body * Eigen::Vector3d::UnitX();
  return std::atan2(forward.y(), forward.x());
}

KinematicTwist rig_twist(const GoalControlParams& params, const GroundGoal& goal, const GoalFeedback& feedback,
                         double height_m) {
  KinematicTwist twist;
  const Eigen::Vector2d to_goal = goal.goal_m - feedback.position_m.head<2>();
  const double distance = to_goal.norm();
  if (distance > 0.0) {
    const double speed = std::min(goal.speed_m_s, params.position_gain_per_s * distance);
    twist.linear_m_s.head<2>() = to_goal * (speed / distance);
  }
  twist.linear_m_s.z() = params.position_gain_per_s * (height_m - feedback.position_m.z());
  if (const std::optional<double> yaw = wanted_yaw(params, goal, to_goal)) {
    const double error = wrap_angle(*yaw - yaw_of(feedback.world_from_body));
    twist.yaw_rate_rad_s = std::clamp(params.yaw_gain_per_s * error, -params.max_yaw_rate_rad_s, params.max_yaw_rate_rad_s);
  }
  return twist;
}

FlightReference advance_reference(const GoalControlParams& params, const FlightReference& previous,
                                  const GroundGoal& goal, const GoalFeedback& feedback, double height_m, double dt_s) {
  FlightReference next = previous;
  next.position_m.z() = height_m;
  next.velocity_m_s.setZero();
  const Eigen::Vector2d to_goal = goal.goal_m - previous.position_m.head<2>();
  const double distance = to_goal.norm();
  const double lead = (previous.position_m.head<2>() - feedback.position_m.head<2>()).norm();
  if (distance > 0.0 && lead < params.leash_m) {
    const double step = std::min(distance, goal.speed_m_s * dt_s);
    next.position_m.head<2>() += to_goal * (step / distance);
    next.velocity_m_s.head<2>() = to_goal * (step / dt_s / distance);
  }
  std::optional<double> yaw = goal.yaw_rad;
  if (!yaw && distance > params.arrival_radius_m) yaw = std::atan2(to_goal.y(), to_goal.x());
  if (yaw) {
    const double max_turn = params.max_yaw_rate_rad_s * dt_s;
    next.yaw_rad = wrap_angle(previous.yaw_rad + std::clamp(wrap_angle(*yaw - previous.yaw_rad), -max_turn, max_turn));
  }
  return next;
}

WalkerSteering walker_steering(const GoalControlParams& params, const GroundGoal& goal, const GoalFeedback& feedback) {
  WalkerSteering steering;
  const Eigen::Vector2d to_goal = goal.goal_m - feedback.position_m.head<2>();
  if (to_goal.norm() <= params.arrival_radius_m) {
    steering.stand = true;
    return steering;
  }
  const double error = wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - yaw_of(feedback.world_from_body));
  steering.turn = std::clamp(params.turn_gain_per_rad * error, -1.0, 1.0);
  return steering;
}

std::vector<LegGait> steered_gait(const GoalControlParams& params, const std::vector<LegGait>& base, double turn) {
  std::vector<LegGait> gait = base;
  for (std::size_t leg = 0; leg < gait.size(); ++leg) {
    const bool left = leg % 2 == 0;
    const double scale = std::min(left ? 1.0 - turn : 1.0 + turn, params.max_stride_scale);
    gait[leg].swing.amplitude_rad *= std::max(scale, 0.0);
  }
  return gait;
}

}  // namespace mite::robots
