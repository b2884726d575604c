#include <gtest/gtest.h>

#include <cstring>

#include "autonomy/locomote/random_shooting.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

// s' = A s + B a, with a stated cost so op counting can be checked.
class LinearModel final : public DynamicsModel {
 public:
  LinearModel(Eigen::MatrixXd a, Eigen::MatrixXd b) : a_(std::move(a)), b_(std::move(b)) {}
  Eigen::Index state_dimension() const override { return a_.rows(); }
  Eigen::Index action_dimension() const override { return b_.cols(); }
  Eigen::VectorXd predict(const Eigen::VectorXd& s, const Eigen::VectorXd& u) const override { return a_ * s + b_ * u; }
  OpCounts cost_per_prediction() const override {
    OpCounts ops;
    ops.multiply_accumulates = static_cast<std::uint64_t>(a_.size() + b_.size());
    return ops;
  }

 private:
  Eigen::MatrixXd a_, b_;
};

// Double integrator (position, velocity), dt = 0.1, force in [-1, 1].
LinearModel double_integrator() {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 1.0, 0.1, 0.0, 1.0;
  b << 0.0, 0.1;
  return LinearModel(a, b);
}

double regulate(const Eigen::VectorXd&, const Eigen::VectorXd& u, const Eigen::VectorXd& next) {
  return -(next.squaredNorm() + 0.01 * u.squaredNorm());
}

const Box kUnitForce{Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};

TEST(RandomShooting, OneStepPicksTheNearOptimalAction) {
  // s' = s + u with reward -s'^2 from s = 0.5: the optimum is u = -0.5.
  const LinearModel model(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1));
  auto reward = [](const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd& next) { return -next.squaredNorm(); };
  sim::RandomStream rng(4, "test/mpc");
  const ShootingPlan plan = plan_random_shooting(model, reward, Eigen::VectorXd::Constant(1, 0.5), kUnitForce,
                                                 RandomShootingParams{1, 400, 1.0}, rng);
  EXPECT_NEAR(plan.first_action(0), -0.5, 0.02);
  EXPECT_EQ(plan.ops.model_predictions, 400u);
  EXPECT_EQ(plan.ops.multiply_accumulates, 800u);
  EXPECT_EQ(plan.reward_evaluations, 400u);
}

TEST(RandomShooting, ClosedLoopRegulatesTheDoubleIntegrator) {
  const LinearModel model = double_integrator();
  sim::RandomStream rng(9, "test/mpc");
  Eigen::VectorXd state(2);
  state << 1.0, 0.0;
  const RandomShootingParams params{15, 200, 1.0};
  double closed_loop_cost = 0.0;
  for (int step = 0; step < 60; ++step) {
    const ShootingPlan plan = plan_random_shooting(model, regulate, state, kUnitForce, params, rng);
    ASSERT_TRUE(kUnitForce.contains(plan.first_action));
    state = model.predict(state, plan.first_action);
    closed_loop_cost += state.squaredNorm();
  }
  // Doing nothing keeps the state at (1, 0): cost 60. MPC must drive it close to the origin.
  EXPECT_LT(state.norm(), 0.25);
  EXPECT_LT(closed_loop_cost, 0.5 * 60.0);
}

TEST(RandomShooting, RepeatsBitForBitAndRefusesBadInput) {
  const LinearModel model = double_integrator();
  auto plan_once = [&] {
    sim::RandomStream rng(2, "test/mpc");
    return plan_random_shooting(model, regulate, Eigen::Vector2d(0.3, -0.2), kUnitForce, RandomShootingParams{8, 64, 0.95}, rng);
  };
  const ShootingPlan a = plan_once(), b = plan_once();
  EXPECT_EQ(std::memcmp(a.actions.data(), b.actions.data(), sizeof(double) * static_cast<std::size_t>(a.actions.size())), 0);
  EXPECT_EQ(a.predicted_return, b.predicted_return);

  const sim::Problems problems = RandomShootingParams{0, 10, 1.5}.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "horizon: expected an integer >= 1, got 0");
  EXPECT_EQ(problems[1], "discount: expected a number in [0, 1], got 1.5");
  sim::RandomStream rng(1, "test/mpc");
  EXPECT_THROW(plan_random_shooting(model, regulate, Eigen::VectorXd::Zero(3), kUnitForce, RandomShootingParams{}, rng),
               std::invalid_argument);
}

}  // namespace
}  // namespace mite::locomote
