#include "robots/quadrotor.hpp"

#include <cmath>
#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mite::robots {
namespace {

struct HoverRun {
  double final_position_error_m = 0.0;
  double max_position_error_after_settling_m = 0.0;
  double max_tilt_after_settling_rad = 0.0;
  double work_j = 0.0;
  std::uint64_t hash = 0;
};

double tilt_of(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

HoverRun hover(const QuadrotorParams& params, sim::Time duration, sim::Time settle) {
  sim::World world{sim::WorldParams{}};
  Quadrotor quad(world, params);
  HoverRun run;
  while (world.time() < duration) {
    quad.apply_controls(world.time());
    world.step();
    quad.after_step();
    const sim::BodyState s = quad.state().body;
    if (world.time() >= settle) {
      run.max_position_error_after_settling_m =
          std::max(run.max_position_error_after_settling_m, (s.pose.position - params.start_position_m).norm());
      run.max_tilt_after_settling_rad = std::max(run.max_tilt_after_settling_rad, tilt_of(s.pose.orientation));
    }
  }
  run.final_position_error_m = (quad.state().body.pose.position - params.start_position_m).norm();
  run.work_j = quad.total_work_j();
  sim::StateHash hash;
  world.hash_state(hash);
  hash.add_double(run.work_j);
  run.hash = hash.value();
  return run;
}

QuadrotorParams perturbed() {
  QuadrotorParams p;
  p.start_position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  p.start_velocity_m_s = Eigen::Vector3d(0.3, -0.2, 0.2);
  p.start_body_rates_rad_s = Eigen::Vector3d(1.0, -0.8, 0.5);
  return p;
}

TEST(Quadrotor, PidHoverRecoversFromAPerturbationWithinBound) {
  const HoverRun run = hover(perturbed(), 6 * sim::kSecond, 3 * sim::kSecond);
  std::printf("hover: final error %.4g m, max error after 3 s %.4g m, max tilt after 3 s %.4g rad, work %.4g J\n",
              run.final_position_error_m, run.max_position_error_after_settling_m, run.max_tilt_after_settling_rad,
              run.work_j);
  EXPECT_LT(run.max_position_error_after_settling_m, 0.02);
  EXPECT_LT(run.max_tilt_after_settling_rad, 0.02);
}

TEST(Quadrotor, HoverIsDeterministicBitForBit) {
  const HoverRun a = hover(perturbed(), 2 * sim::kSecond, sim::kSecond);
  const HoverRun b = hover(perturbed(), 2 * sim::kSecond, sim::kSecond);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.work_j, b.work_j);
}

TEST(Quadrotor, HoverWorkIsTheMomentumTheoryPower) {
  // At rest in hover each rotor carries m g / 4, so the work rate is 4 T^1.5 / sqrt(2 rho A).
  QuadrotorParams p;
  const HoverRun run = hover(p, sim::kSecond, 0);
  const double t = p.airframe.mass_kg * 9.81 / 4.0;
  const double expected_w = 4.0 * induced_power_w(p.airframe, t);
  EXPECT_NEAR(run.work_j, expected_w * 1.0, 1e-3 * expected_w);
  EXPECT_LT(run.max_position_error_after_settling_m, 1e-4);
}

TEST(Quadrotor, InducedPowerByHand) {
  QuadrotorAirframe a;
  a.rotor_radius_m = 0.02;
  a.air_density_kg_m3 = 1.2;
  const double area = 3.141592653589793 * 0.02 * 0.02;
  EXPECT_NEAR(induced_power_w(a, 0.09), std::pow(0.09, 1.5) / std::sqrt(2.0 * 1.2 * area), 1e-15);
  EXPECT_EQ(induced_power_w(a, 0.0), 0.0);
}

TEST(Quadrotor, MixerInvertsTheAllocation) {
  QuadrotorAirframe a;
  const Wrench w{0.3, Eigen::Vector3d(1e-3, -2e-3, 1e-4)};
  const RotorThrusts t = mix(a, w);
  const Wrench back = wrench_from_thrusts(a, t);
  EXPECT_NEAR(back.thrust_n, w.thrust_n, 1e-12);
  EXPECT_LT((back.torque_nm - w.torque_nm).norm(), 1e-12);
  // Positive roll torque (about +x) comes from the left rotors (1, 2) pushing harder.
  const RotorThrusts roll = mix(a, Wrench{0.3, Eigen::Vector3d(1e-3, 0, 0)});
  EXPECT_GT(roll[1], roll[0]);
  EXPECT_GT(roll[2], roll[3]);
}

TEST(Quadrotor, MixerClampsToTheMotorRange) {
  QuadrotorAirframe a;
  const RotorThrusts t = mix(a, Wrench{10.0, Eigen::Vector3d(0.0, 0.0, 0.01)});
  for (double x : t) EXPECT_EQ(x, a.max_thrust_per_rotor_n);
  const RotorThrusts none = mix(a, Wrench{0.0, Eigen::Vector3d(0.0, 0.0, 0.0)});
  for (double x : none) EXPECT_EQ(x, 0.0);
}

TEST(Quadrotor, MotorLagIsFirstOrder) {
  // After one time constant of a held step command, 1 - 1/e of the step is reached.
  double thrust = 0.0;
  const double dt = 1e-3, tau = 0.03;
  for (int i = 0; i < 30; ++i) thrust = lagged_thrust(thrust, 0.1, dt, tau);
  EXPECT_NEAR(thrust, 0.1 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_EQ(lagged_thrust(0.02, 0.1, dt, 0.0), 0.1);
}

TEST(Quadrotor, EqualMotorThrustAboveWeightClimbsStraight) {
  sim::World world{sim::WorldParams{}};
  QuadrotorParams p;
  Quadrotor quad(world, p);
  const double each = 1.2 * p.airframe.mass_kg * 9.81 / 4.0;
  quad.command(MotorCommand{{each, each, each, each}});
  for (int i = 0; i < 500; ++i) {
    quad.apply_controls(world.time());
    world.step();
    quad.after_step();
  }
  const sim::BodyState s = quad.state().body;
  EXPECT_GT(s.pose.position.z(), p.start_position_m.z() + 0.1);
  EXPECT_LT(s.pose.position.head<2>().norm(), 1e-9);
  EXPECT_LT(s.angular_velocity.norm(), 1e-9);
}

TEST(Quadrotor, AttitudeCommandTiltsAndDrifts) {
  sim::World world{sim::WorldParams{}};
  QuadrotorParams p;
  Quadrotor quad(world, p);
  const double hover = p.airframe.mass_kg * 9.81;
  quad.command(AttitudeCommand{0.0, 0.1, 0.0, hover / std::cos(0.1)});  // nose down: accelerate +x
  for (int i = 0; i < 1000; ++i) {
    quad.apply_controls(world.time());
    world.step();
    quad.after_step();
  }
  const sim::BodyState s = quad.state().body;
  const Eigen::Vector3d forward = s.pose.orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::asin(-forward.z()), 0.1, 0.01);
  EXPECT_GT(s.linear_velocity.x(), 0.5);
}

TEST(Quadrotor, DisabledRotorsFall) {
  sim::World world{sim::WorldParams{}};
  Quadrotor quad(world, QuadrotorParams{});
  quad.disable();
  for (int i = 0; i < 200; ++i) {
    quad.apply_controls(world.time());
    world.step();
    quad.after_step();
  }
  EXPECT_EQ(quad.total_work_j(), 0.0);
  EXPECT_NEAR(quad.state().body.linear_velocity.z(), -9.81 * 0.2, 0.01);
  for (double t : quad.state().thrusts_n) EXPECT_EQ(t, 0.0);
}

TEST(Quadrotor, ValidationNamesTheField) {
  QuadrotorParams p;
  p.airframe.mass_kg = -1.0;
  p.controller.rate.y.kp = -2.0;
  const sim::Problems problems = p.validate();
  EXPECT_THAT(problems, ::testing::Contains(::testing::HasSubstr("airframe/mass_kg: expected a number in")));
  EXPECT_THAT(problems, ::testing::Contains(::testing::HasSubstr("controller/rate/y/kp: expected a number in [0,")));
  EXPECT_TRUE(QuadrotorParams{}.validate().empty());
  sim::World world{sim::WorldParams{}};
  EXPECT_THROW(Quadrotor(world, p), std::invalid_argument);
  Quadrotor quad(world, QuadrotorParams{});
  EXPECT_THROW(quad.command(MotorCommand{{0.1, -0.1, 0.1, 0.1}}), std::invalid_argument);
  // A non-finite command is a diverged controller, which a run reports as a simulation failure.
  const double nan = std::nan("");
  EXPECT_THROW(quad.command(MotorCommand{{0.1, nan, 0.1, 0.1}}), sim::NumericDivergence);
  EXPECT_THROW(quad.command(RateCommand{{0.0, nan, 0.0}, 0.1}), sim::NumericDivergence);
  EXPECT_THROW(quad.command(PositionCommand{{0.0, 0.0, nan}, 0.0}), sim::NumericDivergence);
}


// A path like the explore mission's legs: 0.5 m/s at most, with a turn of the heading.
WaypointPath test_path() {
  WaypointPath path;
  path.waypoints = {{0, {0.0, 0.0, 0.3}, 0.0},
                    {2 * sim::kSecond, {0.8, 0.3, 0.3}, 0.5},
                    {4 * sim::kSecond, {1.2, 1.0, 0.4}, 1.5},
                    {6 * sim::kSecond, {0.6, 1.4, 0.3}, 3.0}};
  return path;
}

TEST(Quadrotor, PathCommandFollowsTheScriptedPathWithTheControllersLag) {
  QuadrotorParams p;
  p.start_position_m = Eigen::Vector3d(0.0, 0.0, 0.3);
  sim::World world{sim::WorldParams{}};
  Quadrotor quad(world, p);
  const WaypointPath path = test_path();
  quad.command(PathCommand{path});
  double max_error = 0.0, max_yaw_error = 0.0;
  while (world.time() < 8 * sim::kSecond) {
    quad.apply_controls(world.time());
    world.step();
    quad.after_step();
    const sim::BodyState s = quad.state().body;
    const PathSample want = path_at(path, world.time());
    max_error = std::max(max_error, (s.pose.position - want.position_m).norm());
    const Eigen::Vector3d forward = s.pose.orientation * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d want_forward = want.orientation * Eigen::Vector3d::UnitX();
    const double yaw_error = std::remainder(std::atan2(forward.y(), forward.x()) - std::atan2(want_forward.y(), want_forward.x()), 2 * M_PI);
    max_yaw_error = std::max(max_yaw_error, std::abs(yaw_error));
  }
  std::printf("path: max position error %.4g m, max yaw error %.4g rad, final error %.4g m\n", max_error, max_yaw_error,
              (quad.state().body.pose.position - path.waypoints.back().position_m).norm());
  EXPECT_LT(max_error, 0.05);      // it flies the path, with a few centimetres of lag
  EXPECT_GT(max_error, 1e-4);      // and by its own dynamics: it is not placed on the path
  // Heading follows the path's yaw (across the +-pi wrap at the end) through the attitude
  // loop, which has no rate feed-forward: 0.25 rad behind at the path's 0.75 rad/s.
  EXPECT_LT(max_yaw_error, 0.3);
  EXPECT_LT((quad.state().body.pose.position - path.waypoints.back().position_m).norm(), 0.01);  // at rest at the end

  // Holding a position is the special case of a still target: the velocity feed-forward leaves it as it was.
  const HoverRun a = hover(perturbed(), 2 * sim::kSecond, sim::kSecond);
  WaypointPath still;
  still.waypoints = {{0, perturbed().start_position_m, 0.0}};
  sim::World w2{sim::WorldParams{}};
  Quadrotor held(w2, perturbed());
  held.command(PathCommand{still});
  while (w2.time() < 2 * sim::kSecond) {
    held.apply_controls(w2.time());
    w2.step();
    held.after_step();
  }
  EXPECT_EQ((held.state().body.pose.position - perturbed().start_position_m).norm(), a.final_position_error_m);
}

TEST(Quadrotor, PathCommandMustBeAValidPath) {
  sim::World world{sim::WorldParams{}};
  Quadrotor quad(world, QuadrotorParams{});
  EXPECT_THROW(quad.command(PathCommand{}), std::invalid_argument);  // no waypoint
  WaypointPath backwards = test_path();
  backwards.waypoints[2].time = backwards.waypoints[1].time;
  EXPECT_THROW(quad.command(PathCommand{backwards}), std::invalid_argument);
}

}  // namespace
}  // namespace mite::robots
