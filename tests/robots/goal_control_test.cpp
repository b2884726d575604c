#include "robots/goal_control.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace mite::robots {
namespace {

constexpr double kPi = std::numbers::pi;

GoalFeedback at(const Eigen::Vector3d& position, double yaw_rad) {
  GoalFeedback f;
  f.position_m = position;
  f.world_from_body = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return f;
}

TEST(GoalControl, AnglesWrapIntoMinusPiPi) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(yaw_of(at({0, 0, 0}, 2.0).world_from_body), 2.0, 1e-12);
}

TEST(GoalControl, RigTwistCruisesThenSlowsAndFacesTravel) {
  const GoalControlParams p;
  const GroundGoal goal{{1.0, 0.0}, 0.2, std::nullopt};
  // Far: the cruise speed along the goal direction, turning towards it (facing +y, the goal at +x).
  const KinematicTwist far = rig_twist(p, goal, at({0, 0, 0.3}, kPi / 2), 0.3);
  EXPECT_NEAR(far.linear_m_s.x(), 0.2, 1e-12);
  EXPECT_NEAR(far.linear_m_s.y(), 0.0, 1e-12);
  EXPECT_NEAR(far.linear_m_s.z(), 0.0, 1e-12);
  EXPECT_NEAR(far.yaw_rate_rad_s, -p.max_yaw_rate_rad_s, 1e-12);  // -pi/2 x 3 clamped to -2
  // Near: gain x distance; z error corrected at the gain; a held heading is the goal's.
  const GroundGoal facing{{1.0, 0.0}, 0.2, 0.1};
  const KinematicTwist near = rig_twist(p, facing, at({0.95, 0, 0.25}, 0.0), 0.3);
  EXPECT_NEAR(near.linear_m_s.x(), 2.0 * 0.05, 1e-12);
  EXPECT_NEAR(near.linear_m_s.z(), 2.0 * 0.05, 1e-12);
  EXPECT_NEAR(near.yaw_rate_rad_s, 3.0 * 0.1, 1e-12);
  // Arrived with no heading asked: no turn.
  EXPECT_EQ(rig_twist(p, goal, at({1.0, 0.0, 0.3}, 1.0), 0.3).yaw_rate_rad_s, 0.0);
}

TEST(GoalControl, QuadrotorReferenceMovesAtCruiseSpeedOnALeash) {
  const GoalControlParams p;
  const GroundGoal goal{{1.0, 0.0}, 0.5, std::nullopt};
  FlightReference r;
  r.position_m = {0, 0, 0.4};
  const FlightReference next = advance_reference(p, r, goal, at({0, 0, 0.5}, 0.0), 0.5, 0.01);
  EXPECT_NEAR(next.position_m.x(), 0.005, 1e-12);
  EXPECT_NEAR(next.position_m.z(), 0.5, 1e-12);  // the hover height
  EXPECT_NEAR(next.velocity_m_s.x(), 0.5, 1e-12);
  EXPECT_NEAR(next.yaw_rad, 0.0, 1e-12);
  // More than leash_m ahead of the feedback: it waits, at rest.
  r.position_m = {0.2, 0, 0.5};
  const FlightReference waiting = advance_reference(p, r, goal, at({0, 0, 0.5}, 0.0), 0.5, 0.01);
  EXPECT_EQ(waiting.position_m, r.position_m);
  EXPECT_EQ(waiting.velocity_m_s.norm(), 0.0);
  // It never passes the goal.
  r.position_m = {0.999, 0, 0.5};
  const FlightReference last = advance_reference(p, r, goal, at({0.99, 0, 0.5}, 0.0), 0.5, 0.01);
  EXPECT_NEAR(last.position_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(last.velocity_m_s.x(), 0.1, 1e-9);
}

// The reference's heading turns at most max_yaw_rate_rad_s: an instant half turn (the direction
// of travel jumping with a new waypoint) spun the quadrotor at up to 4.5 rad/s, 26 degrees
// between two 10 Hz frames, and on explore_quadrotor_mission seed 9 its estimate's error grew
// about 2.5 times faster per period in those turns than in slow ones (docs/MISSION.md).
TEST(GoalControl, QuadrotorReferenceTurnsAtMostAtTheMaximumYawRate) {
  const GoalControlParams p;  // 2 rad/s
  FlightReference r;
  r.position_m = {0, 0, 0.4};
  r.yaw_rad = 0.0;
  const GroundGoal behind{{-1.0, 0.0}, 0.2, std::nullopt};
  const FlightReference next = advance_reference(p, r, behind, at({0, 0, 0.4}, 0.0), 0.4, 0.01);
  EXPECT_NEAR(std::abs(next.yaw_rad), p.max_yaw_rate_rad_s * 0.01, 1e-12);
  // A heading asked for (facing a card) is turned to at the same rate, the short way round.
  FlightReference near_pi = r;
  near_pi.yaw_rad = 3.1;
  const GroundGoal facing{{0.0, 0.0}, 0.2, -3.1};
  const FlightReference across = advance_reference(p, near_pi, facing, at({0, 0, 0.4}, 3.1), 0.4, 0.01);
  EXPECT_NEAR(across.yaw_rad, wrap_angle(3.1 + 0.02), 1e-12);
  // Close to the wanted heading it lands on it.
  const GroundGoal ahead{{1.0, 0.0}, 0.2, 0.005};
  EXPECT_NEAR(advance_reference(p, r, ahead, at({0, 0, 0.4}, 0.0), 0.4, 0.01).yaw_rad, 0.005, 1e-12);
}

TEST(GoalControl, WalkerTurnsTowardsTheGoalByStrideDifferential) {
  GoalControlParams p;
  p.arrival_radius_m = 0.02;
  // The goal 90 degrees to the left: a full left turn (the right legs stride longer).
  const WalkerSteering left = walker_steering(p, GroundGoal{{0.0, 0.5}, 0.2, std::nullopt}, at({0, 0, 0}, 0.0));
  EXPECT_FALSE(left.stand);
  EXPECT_EQ(left.turn, 1.0);
  const WalkerSteering slight = walker_steering(p, GroundGoal{{1.0, -0.1}, 0.2, std::nullopt}, at({0, 0, 0}, 0.0));
  EXPECT_NEAR(slight.turn, 1.5 * std::atan2(-0.1, 1.0), 1e-12);
  EXPECT_TRUE(walker_steering(p, GroundGoal{{0.01, 0.0}, 0.2, std::nullopt}, at({0, 0, 0}, 0.0)).stand);

  const std::vector<LegGait> base = trot_gait(4, 10.0, 0.3, 0.25);
  const std::vector<LegGait> turned = steered_gait(p, base, 0.5);
  EXPECT_NEAR(turned[0].swing.amplitude_rad, 0.15, 1e-12);  // leg 0: left
  EXPECT_NEAR(turned[1].swing.amplitude_rad, 0.45, 1e-12);  // leg 1: right
  EXPECT_EQ(turned[1].lift.amplitude_rad, base[1].lift.amplitude_rad);
  EXPECT_EQ(turned[1].swing.phase_rad, base[1].swing.phase_rad);
  const std::vector<LegGait> pivot = steered_gait(p, base, 1.0);
  EXPECT_EQ(pivot[2].swing.amplitude_rad, 0.0);
  EXPECT_NEAR(pivot[3].swing.amplitude_rad, 0.3 * p.max_stride_scale, 1e-12);  // capped
}

TEST(GoalControl, ParamsAreValidated) {
  GoalControlParams bad;
  bad.leash_m = 0.0;
  bad.max_stride_scale = 3.0;
  EXPECT_EQ(bad.validate().size(), 2u);
  EXPECT_TRUE(GoalControlParams{}.validate().empty());
}

}  // namespace
}  // namespace mite::robots
