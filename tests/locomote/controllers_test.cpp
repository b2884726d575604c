#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "autonomy/locomote/attitude_pid.hpp"
#include "autonomy/locomote/bayes_opt.hpp"
#include "autonomy/locomote/gait.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

TEST(Gait, TrotMatchesTheWalkersDefaultAndJointTargetsFollowTheSinusoids) {
  const GaitParameters gait = trot_gait_parameters(4);
  EXPECT_TRUE(gait.validate().empty());
  // Legs pair * 2 + side: diagonals (0, 3) and (1, 2) in phase.
  EXPECT_EQ(gait.swing_phases_rad, (std::vector<double>{0.0, std::numbers::pi, std::numbers::pi, 0.0}));
  const Eigen::VectorXd at_zero = joint_targets(gait, 0.0);
  ASSERT_EQ(at_zero.size(), 8);
  EXPECT_DOUBLE_EQ(at_zero(0), 0.0);          // swing of leg 0 at phase 0
  EXPECT_NEAR(at_zero(1), 0.5, 1e-15);        // lift leads by a quarter cycle: offset + amplitude
  const Eigen::VectorXd quarter = joint_targets(gait, 0.025);  // a quarter period of 10 Hz
  EXPECT_NEAR(quarter(0), 0.3, 1e-12);
  EXPECT_NEAR(quarter(2), -0.3, 1e-12);       // leg 1 half a cycle behind
  EXPECT_NEAR(quarter(6), 0.3, 1e-12);        // leg 3 in phase with leg 0
  EXPECT_NEAR(quarter(1), 0.25, 1e-12);
  EXPECT_GE(joint_targets(gait, 0.0123).minCoeff(), -0.3 - 1e-12);
  EXPECT_NEAR((joint_targets(gait, 0.1 + 0.0123) - joint_targets(gait, 0.0123)).norm(), 0.0, 1e-12);  // periodic
}

TEST(Gait, SearchSpaceRoundTripsWithAndWithoutPhases) {
  const GaitSearchSpace fixed;  // 4 legs, trot phases kept
  const Box box = fixed.bounds();
  ASSERT_EQ(box.dimensions(), 6);
  EXPECT_EQ(box.lower(0), fixed.min_frequency_hz);
  EXPECT_EQ(box.upper(5), fixed.max_lift_lead_rad);
  GaitParameters gait = trot_gait_parameters(4);
  gait.frequency_hz = 7.0;
  gait.lift_offset_rad = 0.1;
  const GaitParameters back = fixed.from_vector(fixed.to_vector(gait));
  EXPECT_EQ(back.frequency_hz, 7.0);
  EXPECT_EQ(back.lift_offset_rad, 0.1);
  EXPECT_EQ(back.swing_phases_rad, trot_phases(4));

  GaitSearchSpace phased;
  phased.search_phases = true;
  ASSERT_EQ(phased.bounds().dimensions(), 9);
  gait.swing_phases_rad = {0.0, 1.0, 2.0, 3.0};
  EXPECT_EQ(phased.from_vector(phased.to_vector(gait)).swing_phases_rad, gait.swing_phases_rad);
  EXPECT_THROW(fixed.to_vector(gait), std::invalid_argument);  // phases would be lost
  gait.swing_phases_rad[0] = 0.5;
  EXPECT_THROW(phased.to_vector(gait), std::invalid_argument);
  EXPECT_THROW(fixed.from_vector(Eigen::VectorXd::Zero(5)), std::invalid_argument);
  EXPECT_THROW(fixed.to_vector(trot_gait_parameters(6)), std::invalid_argument);
}

TEST(Gait, ValidateNamesTheField) {
  GaitParameters gait = trot_gait_parameters(4);
  gait.frequency_hz = 0.0;
  gait.swing_phases_rad[1] = NAN;
  const sim::Problems problems = gait.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "frequency_hz: expected a finite number > 0, got 0");
  EXPECT_EQ(problems[1], "swing_phases_rad/1: expected a finite number, got nan");
  GaitSearchSpace space;
  space.legs = 0;
  space.max_lift_amplitude_rad = 0.01;
  const sim::Problems space_problems = space.validate();
  ASSERT_EQ(space_problems.size(), 2u);
  EXPECT_EQ(space_problems[0], "legs: expected an integer >= 1, got 0");
  EXPECT_EQ(space_problems[1], "max_lift_amplitude_rad: expected a number > min_lift_amplitude_rad (0.05), got 0.01");
  EXPECT_THROW(space.bounds(), std::invalid_argument);
}

TEST(Pid, SearchSpaceSharedAndSeparateAxes) {
  AttitudePidSearchSpace shared;
  const AttitudePidGains gains{{1.0, 0.2, 0.1}, {1.0, 0.2, 0.1}, {0.5, 0.1, 0.05}};
  ASSERT_EQ(shared.bounds().dimensions(), 6);
  const AttitudePidGains back = shared.from_vector(shared.to_vector(gains));
  EXPECT_EQ(back.pitch.kp, 1.0);
  EXPECT_EQ(back.yaw.kd, 0.05);
  AttitudePidGains asymmetric = gains;
  asymmetric.pitch.kp = 2.0;
  EXPECT_THROW(shared.to_vector(asymmetric), std::invalid_argument);
  AttitudePidSearchSpace separate;
  separate.shared_roll_pitch = false;
  ASSERT_EQ(separate.bounds().dimensions(), 9);
  EXPECT_EQ(separate.from_vector(separate.to_vector(asymmetric)).pitch.kp, 2.0);
  EXPECT_EQ(separate.bounds().upper(8), separate.max_yaw_gains.kd);

  AttitudePidSearchSpace bad;
  bad.min_gains.ki = -1.0;
  const sim::Problems problems = bad.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "min_gains/ki: expected a number in [0, 1e+09], got -1");
  EXPECT_EQ((AttitudePidGains{{-1, 0, 0}, {}, {}}.validate().at(0)), "roll/kp: expected a number in [0, 1e+09], got -1");
}

// PID with a clamped integrator and differenced derivative, as the quadrotor's controller.
double pid_step(const PidGains& g, double& integral, double& previous_error, bool first, double error, double dt) {
  integral = std::clamp(integral + error * dt, -1.0, 1.0);
  const double derivative = first ? 0.0 : (error - previous_error) / dt;
  previous_error = error;
  return g.kp * error + g.ki * integral + g.kd * derivative;
}

// Integrated squared attitude error of a 1 s step response of a rigid axis (inertia 0.05, light
// damping) under PID, at 200 Hz; roll/pitch target 0.2 rad, yaw target 0.5 rad. Normalised so
// that holding zero torque costs 1 per axis.
double step_response_cost(const AttitudePidGains& gains) {
  const double dt = 0.005;
  auto axis_cost = [&](const PidGains& g, double target) {
    double integral = 0.0, previous_error = 0.0;
    double angle = 0.0, rate = 0.0, cost = 0.0;
    for (int step = 0; step < 200; ++step) {
      const double command = pid_step(g, integral, previous_error, step == 0, target - angle, dt);
      const double torque = std::clamp(command, -20.0, 20.0);
      rate += (torque - 0.1 * rate) / 0.05 * dt;
      angle += rate * dt;
      cost += (target - angle) * (target - angle) * dt;
      if (!std::isfinite(angle)) return 1e3;
    }
    return cost / (target * target);
  };
  return axis_cost(gains.roll, 0.2) + axis_cost(gains.pitch, 0.2) + axis_cost(gains.yaw, 0.5);
}

// 6 gains, 30 evaluations: on single seeds random search sometimes wins (seed 4 here), so the
// claim is about the mean over seeds.
TEST(Pid, BayesianOptimisationTunesAttitudeGains) {
  const AttitudePidSearchSpace space;
  const Objective cost = [&](const Eigen::VectorXd& v) { return step_response_cost(space.from_vector(v)); };
  const int budget = 30;
  double bo_total = 0.0, random_total = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const OptimisationResult bo =
        minimise(cost, space.bounds(), budget, BayesOptParams{}, sim::RandomStream(seed, "test/pid"));
    sim::RandomStream random_rng(seed, "test/pid-random");
    const OptimisationResult random = random_search(cost, space.bounds(), budget, Goal::minimise, random_rng);
    // Holding zero torque costs 3; a well-damped response stays far below.
    EXPECT_LT(bo.best_score, 0.3) << "seed " << seed;
    bo_total += bo.best_score;
    random_total += random.best_score;
  }
  EXPECT_LT(bo_total, random_total);
}

}  // namespace
}  // namespace mite::locomote
