// Robots in mission control (scenarios/run/robot_model.hpp): ordered to a goal, they reach it on
// the truth as feedback; on a biased feedback they end off by the bias (the controllers act on
// the feedback, not the truth); driven into a wall they count bumps from the physics' contacts.
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "robots/goal_control.hpp"
#include "scenarios/run/robot_model.hpp"

namespace mite::scenarios {
namespace {

constexpr double kPi = std::numbers::pi;

RobotConfig rig_config(const Eigen::Vector3d& start) {
  RobotConfig c;
  c.name = c.rig.name = "rig";
  c.kind = "rig";
  c.control = ControlMode::mission;
  c.rig.start = sim::Pose{start, Eigen::Quaterniond::Identity()};
  return c;
}

RobotConfig quadrotor_config(const Eigen::Vector3d& start) {
  RobotConfig c;
  c.name = c.quadrotor.params.name = "quad";
  c.kind = "quadrotor";
  c.control = ControlMode::mission;
  c.quadrotor.params.start_position_m = start;
  return c;
}

RobotConfig walker_config() {
  RobotConfig c;
  c.name = c.walker.name = "walker";
  c.kind = "walker";
  c.control = ControlMode::mission;
  return c;
}

sim::WorldParams world_params(const RobotConfig& c) {
  sim::WorldParams wp;
  if (c.kind == "walker") wp.solver_iterations = robots::kWalkerMinSolverIterations;
  return wp;
}

// The truth of `body`, shifted by `bias`, as the feedback an estimator would give.
estimate::EstimatedState biased_truth(const sim::World& world, sim::BodyIndex body, const Eigen::Vector3d& bias) {
  const sim::BodyState s = world.body_state(body);
  estimate::EstimatedState e;
  e.time = world.time();
  e.position_m = s.pose.position + bias;
  e.velocity_m_s = s.linear_velocity;
  e.world_from_body = s.pose.orientation;
  return e;
}

struct Drive {
  Eigen::Vector3d start{0, 0, 0}, end{0, 0, 0};
  double end_yaw_rad = 0.0;
  double worst_height_error_m = 0.0;  // from the start height, after the first second
  std::int64_t bumps = 0;
  sim::Time arrived = -1;  // first time within `tolerance` of the goal (true position)
};

// Steps `config`'s robot for `duration`, ordered to `goal` from t = 0 (after `hold_first`).
// With a bias, the feedback is set every step to the truth shifted by it.
Drive drive(const RobotConfig& config, const MotionCommand& command, sim::Time duration,
            std::optional<Eigen::Vector3d> bias = std::nullopt, const std::vector<sim::ObstacleSpec>& obstacles = {},
            double tolerance = 0.0, sim::Time hold_first = 0) {
  sim::World world(world_params(config));
  for (const sim::ObstacleSpec& o : obstacles) world.add_obstacle(o);
  std::unique_ptr<RobotModel> robot = make_robot_model(world, config);
  Drive d;
  d.start = world.body_state(robot->body()).pose.position;
  bool commanded = false;
  while (world.time() < duration) {
    if (!commanded && world.time() >= hold_first) {
      robot->command(command);
      commanded = true;
    }
    if (bias) robot->set_feedback(biased_truth(world, robot->body(), *bias));
    robot->apply_controls(world.time());
    world.step();
    robot->after_step();
    const Eigen::Vector3d p = world.body_state(robot->body()).pose.position;
    if (world.time() > sim::kSecond) d.worst_height_error_m = std::max(d.worst_height_error_m, std::abs(p.z() - d.start.z()));
    if (d.arrived < 0 && tolerance > 0.0 && (p.head<2>() - command.goal_m).norm() < tolerance) d.arrived = world.time();
  }
  d.end = world.body_state(robot->body()).pose.position;
  d.end_yaw_rad = robots::yaw_of(world.body_state(robot->body()).pose.orientation);
  d.bumps = robot->bumps();
  return d;
}

MotionCommand go_to(double x, double y, double speed = 0.2) {
  MotionCommand c;
  c.hold = false;
  c.goal_m = {x, y};
  c.speed_m_s = speed;
  return c;
}

sim::ObstacleSpec wall_at_x(double x) {
  sim::ObstacleSpec wall;
  wall.name = "wall";
  wall.shape.kind = sim::ShapeKind::box;
  wall.shape.size = {0.02, 2.0, 2.0};
  wall.pose.position = {x + 0.01, 0.0, 1.0};
  return wall;
}

// Commands `robot` and steps `world` for `duration`; its position then.
Eigen::Vector3d run_for(sim::World& world, RobotModel& robot, const MotionCommand& command, sim::Time duration) {
  robot.command(command);
  for (const sim::Time end = world.time() + duration; world.time() < end;) {
    robot.apply_controls(world.time());
    world.step();
    robot.after_step();
  }
  return world.body_state(robot.body()).pose.position;
}

TEST(MissionControl, RigHoldsUntilItsFirstCommandThenReachesTheGoal) {
  const RobotConfig c = rig_config({0.1, 0.2, 0.3});
  const Drive held = drive(c, go_to(1.0, 0.5), sim::kSecond, std::nullopt, {}, 0.0, 2 * sim::kSecond);
  EXPECT_LT((held.end - held.start).norm(), 1e-9);
  const Drive d = drive(c, go_to(1.0, 0.5), 10 * sim::kSecond);
  EXPECT_LT((d.end.head<2>() - Eigen::Vector2d(1.0, 0.5)).norm(), 1e-3) << d.end.transpose();
  EXPECT_LT(d.worst_height_error_m, 1e-9);
  EXPECT_EQ(d.bumps, 0);
}

TEST(MissionControl, RigOnABiasedFeedbackEndsOffByTheBias) {
  const Eigen::Vector3d bias(0.1, -0.05, 0.0);
  const Drive d = drive(rig_config({0, 0, 0.3}), go_to(1.0, 0.5), 10 * sim::kSecond, bias);
  // It believes it is at the goal: its true position is the goal minus the bias.
  EXPECT_LT((d.end.head<2>() - (Eigen::Vector2d(1.0, 0.5) - bias.head<2>())).norm(), 1e-3) << d.end.transpose();
}

TEST(MissionControl, QuadrotorFliesToTheGoalAtItsHoverHeight) {
  const Drive d = drive(quadrotor_config({0, 0, 0.5}), go_to(1.0, 0.5, 0.3), 10 * sim::kSecond);
  std::printf("quadrotor: end %.4f %.4f %.4f, worst height error %.4f m\n", d.end.x(), d.end.y(), d.end.z(),
              d.worst_height_error_m);
  EXPECT_LT((d.end.head<2>() - Eigen::Vector2d(1.0, 0.5)).norm(), 0.02);
  EXPECT_LT(d.worst_height_error_m, 0.05);
  EXPECT_EQ(d.bumps, 0);  // it never touched an obstacle (there is none)
}

TEST(MissionControl, QuadrotorOnABiasedFeedbackEndsOffByTheBias) {
  const Eigen::Vector3d bias(-0.1, 0.08, 0.0);
  const Drive d = drive(quadrotor_config({0, 0, 0.5}), go_to(1.0, 0.5, 0.3), 10 * sim::kSecond, bias);
  EXPECT_LT((d.end.head<2>() - (Eigen::Vector2d(1.0, 0.5) - bias.head<2>())).norm(), 0.02) << d.end.transpose();
}

// Heading following: a walker facing +x ordered to a goal 90 degrees to its left turns by stride
// differential and walks to it.
TEST(MissionControl, WalkerTurnsTowardsAGoalNinetyDegreesOffAndReachesIt) {
  const Drive d = drive(walker_config(), go_to(0.0, 0.3), 8 * sim::kSecond, std::nullopt, {}, 0.03);
  std::printf("walker: end %.4f %.4f yaw %.3f rad, within 3 cm at %.3f s\n", d.end.x(), d.end.y(), d.end_yaw_rad,
              sim::to_seconds(d.arrived));
  ASSERT_GE(d.arrived, 0) << "never within 3 cm; ended at " << d.end.transpose();
  EXPECT_LT(d.arrived, 5 * sim::kSecond);
  EXPECT_LT((d.end.head<2>() - Eigen::Vector2d(0.0, 0.3)).norm(), 0.03);  // it stands once there
  EXPECT_NEAR(d.end_yaw_rad, kPi / 2, 0.5);  // it turned to face the goal (it walks forwards only)
}

TEST(MissionControl, WalkerOnABiasedFeedbackEndsOffByTheBias) {
  const Eigen::Vector3d bias(0.0, 0.06, 0.0);
  const Drive d = drive(walker_config(), go_to(0.15, 0.0), 10 * sim::kSecond, bias);
  const Eigen::Vector2d believed_goal = Eigen::Vector2d(0.15, 0.0) - bias.head<2>();
  std::printf("walker biased: end %.4f %.4f (goal minus bias %.3f %.3f)\n", d.end.x(), d.end.y(), believed_goal.x(),
              believed_goal.y());
  EXPECT_LT((d.end.head<2>() - believed_goal).norm(), 0.03);
}

TEST(MissionControl, BumpsCountContactsWithAWallNotWithTheGround) {
  // The rig stops at the wall and stays pressed against it: one contact episode, one bump.
  EXPECT_EQ(drive(rig_config({0, 0, 0.3}), go_to(1.0, 0.0), 8 * sim::kSecond, std::nullopt, {wall_at_x(0.5)}).bumps, 1);
  EXPECT_EQ(drive(rig_config({0, 0, 0.3}), go_to(1.0, 0.0), 8 * sim::kSecond).bumps, 0);
  // The quadrotor is stopped by it and keeps pushing: at least one bump, none without the wall.
  const Drive quad = drive(quadrotor_config({0, 0, 0.5}), go_to(1.0, 0.0, 0.3), 6 * sim::kSecond, std::nullopt, {wall_at_x(0.5)});
  EXPECT_GE(quad.bumps, 1);
  EXPECT_LT(quad.end.x(), 0.5);
  // The walker stands on the ground the whole time (ground contacts are not bumps) and walks
  // into a wall 8 cm ahead.
  EXPECT_EQ(drive(walker_config(), go_to(0.3, 0.0), 3 * sim::kSecond).bumps, 0);
  const Drive walker = drive(walker_config(), go_to(0.3, 0.0), 4 * sim::kSecond, std::nullopt, {wall_at_x(0.08)});
  EXPECT_GE(walker.bumps, 1);
  EXPECT_LT(walker.end.x(), 0.08);
}

// A kinematic rig would pass through a wall (ODE stops nothing that is kinematic): it checks
// each step against the obstacles and stops where its box touches the wall.
TEST(MissionControl, ACommandedRigStopsInFrontOfAWallAndReportsTheBump) {
  const RobotConfig c = rig_config({0, 0, 0.3});
  const double half_length = c.rig.body_size_m.x() / 2;
  // Ordered 1 m ahead through a wall whose face is at x = 0.5, at 0.2 m/s: 8 s is time enough to be through.
  const Drive d = drive(c, go_to(1.0, 0.0), 8 * sim::kSecond, std::nullopt, {wall_at_x(0.5)});
  EXPECT_EQ(d.bumps, 1);
  // Its front face is on the wall's face, within 0.1 mm, never past it by more than that.
  EXPECT_NEAR(d.end.x() + half_length, 0.5, 1e-4) << d.end.transpose();
  EXPECT_LT(std::abs(d.end.y()), 1e-9);
  // Ordered diagonally into a wall (45 degrees), it stops too: its box's front never crosses the face.
  const Drive diagonal = drive(c, go_to(1.0, 1.0), 10 * sim::kSecond, std::nullopt, {wall_at_x(0.5)});
  EXPECT_EQ(diagonal.bumps, 1);
  EXPECT_LT(diagonal.end.x() + half_length, 0.5 + 1e-4) << diagonal.end.transpose();
  EXPECT_GT(diagonal.end.x() + half_length, 0.5 - 0.02) << "it got to the wall";
  // Ordered back out, it leaves the wall.
  sim::World world(sim::WorldParams{});
  world.add_obstacle(wall_at_x(0.5));
  std::unique_ptr<RobotModel> rig = make_robot_model(world, c);
  EXPECT_NEAR(run_for(world, *rig, go_to(1.0, 0.0), 5 * sim::kSecond).x() + half_length, 0.5, 1e-4);
  EXPECT_NEAR(run_for(world, *rig, go_to(0.0, 0.0), 5 * sim::kSecond).x(), 0.0, 1e-3) << "a command away from the wall moves it";
  EXPECT_EQ(rig->bumps(), 1);
}

// Against a round pillar, off its centre line: the rig stops at it, and when sent back (a turn
// of more than 90 degrees that would dig a corner into the pillar), it still backs away.
TEST(MissionControl, ARigStoppedAtAPillarBacksAwayWhenSentBack) {
  sim::World world(sim::WorldParams{});
  sim::ObstacleSpec pillar;
  pillar.name = "pillar";
  pillar.shape.kind = sim::ShapeKind::cylinder;
  pillar.shape.radius = 0.08;
  pillar.shape.length = 0.6;
  pillar.pose.position = {0.5, 0.03, 0.3};
  world.add_obstacle(pillar);
  std::unique_ptr<RobotModel> rig = make_robot_model(world, rig_config({0, 0, 0.06}));
  const Eigen::Vector3d stopped = run_for(world, *rig, go_to(1.0, 0.0), 8 * sim::kSecond);
  EXPECT_LT(stopped.x(), 0.5 - 0.08) << "in front of the pillar, not in it";
  EXPECT_GT(stopped.x(), 0.3);
  EXPECT_EQ(rig->bumps(), 1);
  const Eigen::Vector3d back = run_for(world, *rig, go_to(-0.3, -0.2), 10 * sim::kSecond);
  EXPECT_LT((back.head<2>() - Eigen::Vector2d(-0.3, -0.2)).norm(), 1e-3) << back.transpose();
}

TEST(MissionControl, ScriptedRobotsIgnoreCommands) {
  RobotConfig c = quadrotor_config({0, 0, 0.5});
  c.control = ControlMode::script;
  c.quadrotor.command = robots::PositionCommand{{0, 0, 0.5}, 0.0};
  const Drive d = drive(c, go_to(1.0, 0.0), 3 * sim::kSecond);
  EXPECT_LT(d.end.head<2>().norm(), 0.01);
  // A rig's control and its start pose must agree.
  RobotConfig rig = rig_config({0, 0, 0.3});
  rig.control = ControlMode::script;
  sim::World world(sim::WorldParams{});
  EXPECT_THROW(make_robot_model(world, rig), std::invalid_argument);
}

}  // namespace
}  // namespace mite::scenarios
