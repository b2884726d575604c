#include "robots/walker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ode/ode.h>

namespace mite::robots {
namespace {

using ::testing::HasSubstr;

struct WalkRun {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double min_up_z = 1.0;  // smallest z component of the chassis' up axis seen
  double work_j = 0.0;
  std::uint64_t hash = 0;
};

sim::WorldParams walker_world() {
  sim::WorldParams wp;
  wp.solver_iterations = kWalkerMinSolverIterations;
  return wp;
}

WalkRun walk(const WalkerParams& params, sim::Time duration) {
  sim::World world(walker_world());
  Walker walker(world, params);
  WalkRun run;
  run.start = walker.chassis_state().pose.position;
  while (world.time() < duration) {
    walker.apply_controls(world.time());
    world.step();
    walker.after_step();
    const Eigen::Vector3d up = walker.chassis_state().pose.orientation * Eigen::Vector3d::UnitZ();
    run.min_up_z = std::min(run.min_up_z, up.z());
  }
  run.end = walker.chassis_state().pose.position;
  run.work_j = walker.total_work_j();
  sim::StateHash hash;
  world.hash_state(hash);
  for (const ActuatorWork& w : walker.actuator_work()) hash.add_double(w.work_j);
  run.hash = hash.value();
  return run;
}

TEST(Walker, TrotGaitWalksForwardAndStaysUpright) {
  const WalkRun run = walk(WalkerParams{}, 2 * sim::kSecond);
  const Eigen::Vector3d moved = run.end - run.start;
  std::printf("trot 10 Hz, 2 s: %.4f m forward, %.4f m sideways, min up %.4f, work %.4g J\n", moved.x(), moved.y(),
              run.min_up_z, run.work_j);
  EXPECT_GT(moved.x(), 0.05);  // more than a body length in 2 s
  EXPECT_LT(std::abs(moved.y()), 0.25 * moved.x());
  EXPECT_GT(run.min_up_z, 0.95);  // never tilts past ~18 degrees
  EXPECT_GT(run.work_j, 0.0);
}

TEST(Walker, HeadingFollowsStartYaw) {
  WalkerParams params;
  params.start_yaw_rad = 0.5 * 3.141592653589793;  // facing +y
  const WalkRun run = walk(params, sim::kSecond);
  const Eigen::Vector3d moved = run.end - run.start;
  EXPECT_GT(moved.y(), 0.03);
  EXPECT_LT(std::abs(moved.x()), 0.25 * moved.y());
}

TEST(Walker, ZeroAmplitudeStandsStill) {
  WalkerParams params;
  params.gait = trot_gait(4, 10.0, 0.0, 0.0);
  const WalkRun run = walk(params, 2 * sim::kSecond);
  EXPECT_LT((run.end - run.start).head<2>().norm(), 0.001);
  EXPECT_GT(run.min_up_z, 0.999);
  // Standing costs a little work (the motors hold against the solver's jitter), far below walking.
  const WalkRun walking = walk(WalkerParams{}, 2 * sim::kSecond);
  EXPECT_LT(run.work_j, 0.05 * walking.work_j);
}

TEST(Walker, SixLegsWalkToo) {
  WalkerParams params;
  params.legs = 6;
  params.gait = trot_gait(6, 10.0, 0.3, 0.25);
  const WalkRun run = walk(params, sim::kSecond);
  EXPECT_GT(run.end.x() - run.start.x(), 0.03);
  EXPECT_GT(run.min_up_z, 0.95);
}

TEST(Walker, HamrJrScaleWalksInSiUnits) {
  // HAMR-Jr: 22.5 mm, 320 mg (Jayaram et al. 2020); every length halved, masses to 0.32 g.
  WalkerParams p;
  p.body_length_m = 0.0225;
  p.body_width_m = 0.010;
  p.body_height_m = 0.0025;
  p.body_mass_kg = 0.00014;
  p.hip_mass_kg = 0.000035;
  p.leg_mass_kg = 0.00001;
  p.hip_radius_m = 0.0005;
  p.leg_radius_m = 0.00025;
  p.leg_length_m = 0.005;
  p.motor_max_torque_nm = 5e-5;
  p.drop_height_m = 0.0001;
  const WalkRun run = walk(p, sim::kSecond);
  EXPECT_GT(run.end.x() - run.start.x(), 0.03);  // > 1.3 body lengths in 1 s
  EXPECT_GT(run.min_up_z, 0.99);
}

TEST(Walker, DeterministicBitForBit) {
  const WalkRun a = walk(WalkerParams{}, sim::kSecond);
  const WalkRun b = walk(WalkerParams{}, sim::kSecond);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.work_j, b.work_j);
  WalkerParams slower;
  slower.gait = trot_gait(4, 8.0, 0.3, 0.25);
  EXPECT_NE(walk(slower, sim::kSecond).hash, a.hash);
}

// No ground, no gravity: joints carry only what the test applies.
sim::WorldParams free_space() {
  sim::WorldParams wp = walker_world();
  wp.ground = false;
  wp.gravity = Eigen::Vector3d::Zero();
  return wp;
}

// Foot tip of `leg` in the world: the far end of the leg capsule along its local -z.
Eigen::Vector3d foot(const sim::World& world, const WalkerParams& params, int leg) {
  const sim::BodyState s = world.body_state(static_cast<sim::BodyIndex>(2 + 2 * leg));  // chassis, hip0, leg0, ...
  return s.pose.position + s.pose.orientation * Eigen::Vector3d(0.0, 0.0, -0.5 * params.leg_length_m);
}

TEST(Walker, JointSignConventions) {
  sim::World world(free_space());
  WalkerParams params;
  Walker walker(world, params);
  const Eigen::Vector3d left_front = foot(world, params, 0), right_front = foot(world, params, 1);
  std::vector<Eigen::Vector2d> targets(4, Eigen::Vector2d::Zero());
  targets[0] = Eigen::Vector2d(0.3, 0.0);  // swing leg 0 forward
  targets[1] = Eigen::Vector2d(0.0, 0.3);  // splay leg 1 (right) outwards
  walker.set_joint_targets(targets);
  for (int i = 0; i < 300; ++i) {
    walker.apply_controls(world.time());
    world.step();
    walker.after_step();
  }
  const Eigen::Vector3d d0 = foot(world, params, 0) - left_front, d1 = foot(world, params, 1) - right_front;
  EXPECT_GT(d0.x(), 0.002);
  EXPECT_GT(d0.z(), 0.0002);  // a swung leg's foot rises: L (1 - cos 0.3) = 0.45 mm
  EXPECT_LT(d1.y(), -0.002);  // right is -y
  EXPECT_GT(d1.z(), 0.0002);
  const std::vector<LegReading> legs = walker.legs();
  EXPECT_NEAR(legs[0].swing.angle_rad, 0.3, 0.01);
  EXPECT_NEAR(legs[1].lift.angle_rad, 0.3, 0.01);
  EXPECT_NEAR(legs[2].swing.angle_rad, 0.0, 0.01);
}

TEST(Walker, NonFiniteJointTargetIsANumericDivergence) {
  // A controller that produced NaN has diverged: the run stops with a simulation failure (exit 3),
  // not as if the caller had passed bad arguments.
  sim::World world(free_space());
  Walker walker(world, WalkerParams{});
  std::vector<Eigen::Vector2d> targets(4, Eigen::Vector2d::Zero());
  targets[2].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(walker.set_joint_targets(targets), sim::NumericDivergence);
  EXPECT_THROW(walker.set_joint_targets(std::vector<Eigen::Vector2d>(3, Eigen::Vector2d::Zero())), std::invalid_argument);
}

TEST(Walker, MotorTorqueMatchesAnAppliedLoad) {
  // In free space, a torque pair applied to leg 0 and to the chassis about the swing axis must
  // be held by the swing motor alone: its measured torque equals the load.
  sim::World world(free_space());
  WalkerParams params;
  Walker walker(world, params);
  walker.set_joint_targets(std::vector<Eigen::Vector2d>(4, Eigen::Vector2d::Zero()));
  const double load = 5e-5;
  for (int i = 0; i < 500; ++i) {
    walker.apply_controls(world.time());
    const Eigen::Vector3d axis = walker.chassis_state().pose.orientation * Eigen::Vector3d::UnitY();
    world.add_torque(2, load * axis);  // leg 0
    world.add_torque(walker.chassis(), -load * axis);
    world.step();
    walker.after_step();
  }
  const LegReading leg0 = walker.legs()[0];
  EXPECT_NEAR(std::abs(leg0.swing.torque_nm), load, 0.02 * load);
  EXPECT_LT(std::abs(walker.legs()[2].swing.torque_nm), 0.02 * load);
}

TEST(Walker, WorkOfASlowLiftIsThePotentialEnergyGained) {
  // Chassis welded to the world, no ground: raising leg 0 by its lift hinge slowly (0 -> 0.6 rad
  // over 2 s) lifts the leg's centre of mass by (L/2)(1 - cos 0.6); the hip does not move. The
  // metered work must be that potential energy (the kinetic energy is negligible).
  sim::WorldParams wp = walker_world();
  wp.ground = false;
  sim::World world(wp);
  WalkerParams params;
  Walker walker(world, params);
  dJointID weld = dJointCreateFixed(world.ode_world(), nullptr);
  dJointAttach(weld, world.ode_body(walker.chassis()), nullptr);
  dJointSetFixed(weld);
  std::vector<Eigen::Vector2d> targets(4, Eigen::Vector2d::Zero());
  const double z0 = world.body_state(2).pose.position.z();
  const int steps = 2000;
  for (int i = 0; i <= steps; ++i) {
    targets[0].y() = 0.6 * std::min(1.0, static_cast<double>(i) / (steps - 200));  // then hold 0.2 s
    walker.set_joint_targets(targets);
    walker.apply_controls(world.time());
    world.step();
    walker.after_step();
  }
  const double rise = world.body_state(2).pose.position.z() - z0;
  EXPECT_NEAR(rise, 0.5 * params.leg_length_m * (1.0 - std::cos(0.6)), 2e-5);
  const double potential = params.leg_mass_kg * 9.81 * rise;
  const std::vector<ActuatorWork> work = walker.actuator_work();
  std::printf("slow lift: potential energy %.5g J, lift work %.5g J, swing work %.3g J\n", potential, work[1].work_j,
              work[0].work_j);
  EXPECT_NEAR(work[1].work_j, potential, 0.05 * potential);  // leg0/lift
  EXPECT_LT(work[0].work_j, 0.05 * potential);               // leg0/swing barely works
}

TEST(Walker, DisableMakesMotorsLimpAndStopsWork) {
  sim::World world{walker_world()};
  Walker walker(world, WalkerParams{});
  auto run_for = [&](int steps) {
    for (int i = 0; i < steps; ++i) {
      walker.apply_controls(world.time());
      world.step();
      walker.after_step();
    }
  };
  run_for(300);
  const double work_before = walker.total_work_j();
  const double height_before = walker.chassis_state().pose.position.z();
  walker.disable();
  EXPECT_TRUE(walker.disabled());
  run_for(500);
  EXPECT_EQ(walker.total_work_j(), work_before);
  // Limp legs fold: the chassis sinks.
  EXPECT_LT(walker.chassis_state().pose.position.z(), height_before - 0.002);
}

TEST(Walker, ActuatorWorkNamesOneComponentPerJoint) {
  sim::World world{walker_world()};
  Walker walker(world, WalkerParams{});
  const std::vector<ActuatorWork> work = walker.actuator_work();
  ASSERT_EQ(work.size(), 8u);
  EXPECT_EQ(work[0].component, "leg0/swing");
  EXPECT_EQ(work[7].component, "leg3/lift");
}

TEST(Walker, ValidationNamesTheField) {
  WalkerParams p;
  p.legs = 3;
  EXPECT_THAT(p.validate(), ::testing::Contains(HasSubstr("legs: expected an even integer in [4, 8], got 3")));
  p = WalkerParams{};
  p.gait.pop_back();
  EXPECT_THAT(p.validate(), ::testing::Contains(HasSubstr("gait: expected 4 entries (one per leg), got 3")));
  p = WalkerParams{};
  p.gait[2].lift.frequency_hz = -1.0;
  EXPECT_THAT(p.validate(), ::testing::Contains(HasSubstr("gait/2/lift/frequency_hz: expected a number in [0, 1000]")));
  p = WalkerParams{};
  p.leg_radius_m = 0.002;
  EXPECT_THAT(p.validate(), ::testing::Contains(HasSubstr("leg_radius_m: expected less than hip_radius_m")));
  EXPECT_TRUE(WalkerParams{}.validate().empty());
}

TEST(Walker, RefusesAGainTheStepCannotFollow) {
  sim::World world{walker_world()};
  WalkerParams p;
  p.motor_gain_per_s = 2000.0;  // x 1 ms = 2
  EXPECT_THROW(Walker(world, p), std::invalid_argument);
}

TEST(Walker, RefusesAnUnconvergedSolver) {
  sim::World world{sim::WorldParams{}};  // 20 iterations
  try {
    Walker walker(world, WalkerParams{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("solver_iterations is 20; a walker needs at least 50"));
  }
}

}  // namespace
}  // namespace mite::robots
