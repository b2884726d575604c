#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "autonomy/locomote/mbrl.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

// The "real environment": a pendulum (angle, rate) with torque in [-1, 1], dt = 0.1.
Eigen::VectorXd pendulum(const Eigen::VectorXd& s, const Eigen::VectorXd& u) {
  return Eigen::Vector2d(s(0) + 0.1 * s(1), s(1) + 0.1 * (-4.0 * std::sin(s(0)) - 0.1 * s(1) + u(0)));
}

double reward(const Eigen::VectorXd&, const Eigen::VectorXd& u, const Eigen::VectorXd& next) {
  return -(next.squaredNorm() + 0.01 * u.squaredNorm());
}

// u = clamp(-(k0 angle + k1 rate), -1, 1).
Policy feedback(const Eigen::VectorXd& gains) {
  return [gains](const Eigen::VectorXd& s, int) {
    return Eigen::VectorXd::Constant(1, std::clamp(-(gains(0) * s(0) + gains(1) * s(1)), -1.0, 1.0));
  };
}

// Runs `policy` on the real pendulum from `start` for `steps`, recording the transitions.
Transitions collect(const Policy& policy, const Eigen::VectorXd& start, int steps, double* total_reward = nullptr) {
  Transitions t{Eigen::MatrixXd(steps, 2), Eigen::MatrixXd(steps, 1), Eigen::MatrixXd(steps, 2)};
  Eigen::VectorXd s = start;
  double total = 0.0;
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd u = policy(s, k);
    const Eigen::VectorXd next = pendulum(s, u);
    total += reward(s, u, next);
    t.states.row(k) = s.transpose();
    t.actions.row(k) = u.transpose();
    t.next_states.row(k) = next.transpose();
    s = next;
  }
  if (total_reward) *total_reward = total;
  return t;
}

double real_return(const Eigen::VectorXd& gains) {
  double total = 0.0;
  collect(feedback(gains), Eigen::Vector2d(1.0, 0.0), 40, &total);
  return total;
}

struct LoopOutcome {
  std::vector<MbrlIterationReport> reports;
  std::vector<double> real_returns;
};

LoopOutcome run_loop(std::uint64_t seed, bool mlp = false) {
  MbrlParams params;
  params.filter.subset_size = 120;
  params.distill.evaluations = 20;
  params.distill.horizon = 40;
  GpFitParams gp;
  gp.random_starts = 2;
  gp.search.max_evaluations = 100;
  const Box gains{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 10.0)};
  MlpDynamicsParams net;
  net.hidden_units = {32, 32};
  net.ensemble_size = 3;
  net.epochs = 80;
  net.learning_rate = 3e-3;
  ModelBasedLearner learner(params, mlp ? mlp_model_trainer(net) : gp_model_trainer(gp), feedback, reward, Eigen::RowVector2d(1.0, 0.0), gains,
                            sim::RandomStream(seed, "test/mbrl/learner"));
  // D from random actions: repeated trials from the same initial state, as in the paper.
  sim::RandomStream explore(seed, "test/mbrl/random-actions");
  const Policy random_torque = [&](const Eigen::VectorXd&, int) { return Eigen::VectorXd::Constant(1, explore.uniform(-1.0, 1.0)); };
  for (int trial = 0; trial < 4; ++trial) learner.add_transitions(collect(random_torque, Eigen::Vector2d(1.0, 0.0), 25));

  LoopOutcome outcome;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const MbrlIterationReport report = learner.learn();
    outcome.reports.push_back(report);
    outcome.real_returns.push_back(real_return(report.controller));
    learner.add_transitions(collect(feedback(report.controller), Eigen::Vector2d(1.0, 0.0), 40));
  }
  return outcome;
}

class LoopWithModel : public ::testing::TestWithParam<bool> {};

TEST_P(LoopWithModel, LearnsAControllerAndKeepsTheStoreFiltered) {
  const LoopOutcome outcome = run_loop(1, GetParam());
  const double do_nothing = real_return(Eigen::Vector2d::Zero());
  ASSERT_EQ(outcome.reports.size(), 3u);
  // Iteration 0 trains on all 100 random-action transitions; later ones filter D u D' to 120.
  EXPECT_EQ(outcome.reports[0].transitions_stored, 100);
  EXPECT_FALSE(outcome.reports[0].filtered);
  EXPECT_EQ(outcome.reports[1].transitions_aggregated, 140);
  EXPECT_TRUE(outcome.reports[1].filtered);
  EXPECT_EQ(outcome.reports[1].transitions_stored, 120);
  EXPECT_EQ(outcome.reports[2].transitions_received, 40);
  EXPECT_EQ(outcome.reports[2].transitions_stored, 120);
  EXPECT_GT(outcome.reports[1].filter_ops.multiply_accumulates, 0u);
  for (std::size_t i = 0; i < outcome.reports.size(); ++i) {
    EXPECT_GT(outcome.reports[i].training_ops.multiply_accumulates, 0u);
    EXPECT_GE(outcome.reports[i].distill_ops.model_predictions, 20u * 40u);
    // Rewards are negative costs: every distilled controller at least halves the do-nothing cost.
    EXPECT_GT(outcome.real_returns[i], 0.5 * do_nothing) << "iteration " << i;
  }
  // The model's prediction of the controller's return is close to what the real plant gives.
  EXPECT_NEAR(outcome.reports[2].predicted_return, outcome.real_returns[2], 0.1 * std::abs(outcome.real_returns[2]));
}

INSTANTIATE_TEST_SUITE_P(GpAndMlp, LoopWithModel, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "mlp" : "gp"; });

TEST(ModelBasedLearner, RepeatsBitForBit) {
  const LoopOutcome a = run_loop(2), b = run_loop(2);
  for (std::size_t i = 0; i < a.reports.size(); ++i) {
    EXPECT_EQ(std::memcmp(a.reports[i].controller.data(), b.reports[i].controller.data(), 2 * sizeof(double)), 0);
    EXPECT_EQ(a.reports[i].training_ops, b.reports[i].training_ops);
    EXPECT_EQ(a.real_returns[i], b.real_returns[i]);
  }
}

TEST(ModelBasedLearner, RefusesBadInput) {
  MbrlParams params;
  params.filter.subset_size = 0;
  params.distill.horizon = -3;
  const sim::Problems problems = params.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "filter/subset_size: expected an integer >= 1, got 0");
  EXPECT_EQ(problems[1], "distill/horizon: expected an integer >= 1, got -3");
  const Box gains{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 10.0)};
  EXPECT_THROW(ModelBasedLearner(params, gp_model_trainer(GpFitParams{}), feedback, reward, Eigen::RowVector2d(1.0, 0.0),
                                 gains, sim::RandomStream(1, "x")),
               std::invalid_argument);
  ModelBasedLearner learner(MbrlParams{}, gp_model_trainer(GpFitParams{}), feedback, reward, Eigen::RowVector2d(1.0, 0.0),
                            gains, sim::RandomStream(1, "x"));
  EXPECT_THROW(learner.learn(), std::logic_error);
  learner.add_transitions(collect(feedback(Eigen::Vector2d::Zero()), Eigen::Vector2d(1.0, 0.0), 5));
  const Transitions wider{Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Zero(2, 3)};
  EXPECT_THROW(learner.add_transitions(wider), std::invalid_argument);
}

}  // namespace
}  // namespace mite::locomote
