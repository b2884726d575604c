#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "autonomy/locomote/data_filter.hpp"
#include "autonomy/locomote/gp_dynamics.hpp"
#include "autonomy/locomote/random_shooting.hpp"
#include "autonomy/locomote/rollout.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

// Known plant: a lightly damped oscillator driven by a force (position, velocity), dt = 0.1.
Eigen::Vector2d oscillator(const Eigen::VectorXd& s, const Eigen::VectorXd& u) {
  return Eigen::Vector2d(s(0) + 0.1 * s(1), s(1) + 0.1 * (-s(0) - 0.2 * s(1) + u(0)));
}

// Known nonlinear plant: a pendulum (angle, rate) with torque, dt = 0.1.
Eigen::Vector2d pendulum(const Eigen::VectorXd& s, const Eigen::VectorXd& u) {
  return Eigen::Vector2d(s(0) + 0.1 * s(1), s(1) + 0.1 * (-4.0 * std::sin(s(0)) + u(0)));
}

using Plant = Eigen::Vector2d (*)(const Eigen::VectorXd&, const Eigen::VectorXd&);

class PlantModel final : public DynamicsModel {
 public:
  explicit PlantModel(Plant plant) : plant_(plant) {}
  Eigen::Index state_dimension() const override { return 2; }
  Eigen::Index action_dimension() const override { return 1; }
  Eigen::VectorXd predict(const Eigen::VectorXd& s, const Eigen::VectorXd& u) const override { return plant_(s, u); }
  OpCounts cost_per_prediction() const override {
    OpCounts ops;
    ops.multiply_accumulates = 6;
    return ops;
  }

 private:
  Plant plant_;
};

// `count` transitions with states uniform in [-spread, spread]^2 and forces in [-1, 1].
Transitions sample_transitions(Plant plant, int count, double spread, sim::RandomStream& rng) {
  Transitions t{Eigen::MatrixXd(count, 2), Eigen::MatrixXd(count, 1), Eigen::MatrixXd(count, 2)};
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d s(rng.uniform(-spread, spread), rng.uniform(-spread, spread));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, rng.uniform(-1.0, 1.0));
    t.states.row(i) = s.transpose();
    t.actions.row(i) = u.transpose();
    t.next_states.row(i) = plant(s, u).transpose();
  }
  return t;
}

double one_step_rms_error(const DynamicsModel& model, const Transitions& validation) {
  const Eigen::MatrixXd predicted = model.predict_batch(validation.states, validation.actions);
  return std::sqrt((predicted - validation.next_states).squaredNorm() / static_cast<double>(validation.size()));
}

double regulation_reward(const Eigen::VectorXd&, const Eigen::VectorXd& u, const Eigen::VectorXd& next) {
  return -(next.squaredNorm() + 0.01 * u.squaredNorm());
}

TEST(GpDynamics, LearnsAKnownLinearSystem) {
  sim::RandomStream data_rng(1, "test/dynamics/data");
  const Transitions train = sample_transitions(oscillator, 60, 1.0, data_rng);
  const Transitions validation = sample_transitions(oscillator, 200, 1.0, data_rng);
  sim::RandomStream fit_rng(2, "test/dynamics/fit");
  const GpDynamicsModel model = GpDynamicsModel::fit(train, GpFitParams{}, fit_rng);
  // The deltas are ~0.1 in size; predicting "no change" would be off by about that much.
  const PlantModel still([](const Eigen::VectorXd& s, const Eigen::VectorXd&) { return Eigen::Vector2d(s); });
  EXPECT_GT(one_step_rms_error(still, validation), 0.05);
  EXPECT_LT(one_step_rms_error(model, validation), 1e-3);
  EXPECT_GT(model.fit_ops().multiply_accumulates, 0u);
  // Cost per prediction: standardise 3 inputs, then 60 kernel rows of 3 MACs plus the dot, per output.
  EXPECT_EQ(model.cost_per_prediction().multiply_accumulates, 3u + 2u * (60u * 3u + 60u));
  // Uncertainty is small inside the data and grows outside it.
  const Eigen::MatrixXd inside = Eigen::RowVector2d(0.2, -0.3), outside = Eigen::RowVector2d(6.0, 6.0);
  const Eigen::MatrixXd force = Eigen::MatrixXd::Constant(1, 1, 0.5);
  EXPECT_GT(model.predictive_variance(outside, force).minCoeff(), 100.0 * model.predictive_variance(inside, force).maxCoeff());
}

TEST(GpDynamics, MpcOnTheLearnedModelRegulatesTheTruePlant) {
  sim::RandomStream data_rng(3, "test/dynamics/data");
  const Transitions train = sample_transitions(oscillator, 60, 1.5, data_rng);
  sim::RandomStream fit_rng(4, "test/dynamics/fit");
  const GpDynamicsModel model = GpDynamicsModel::fit(train, GpFitParams{}, fit_rng);
  const Box force{Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  sim::RandomStream plan_rng(5, "test/dynamics/mpc");
  Eigen::VectorXd controlled = Eigen::Vector2d(1.0, 0.0), free = controlled;
  double controlled_cost = 0.0, free_cost = 0.0;
  for (int step = 0; step < 40; ++step) {
    const ShootingPlan plan = plan_random_shooting(model, regulation_reward, controlled, force, RandomShootingParams{10, 100, 1.0}, plan_rng);
    controlled = oscillator(controlled, plan.first_action);
    free = oscillator(free, Eigen::VectorXd::Zero(1));
    controlled_cost += controlled.squaredNorm();
    free_cost += free.squaredNorm();
  }
  EXPECT_LT(controlled_cost, 0.5 * free_cost);
  EXPECT_LT(controlled.norm(), 0.5 * free.norm());
}

TEST(GpDynamics, FilteredDataBeatsARandomSubsetOnSkewedData) {
  // As in the paper's experiment, most transitions sit near the initial state; validation covers
  // a broader region. 95 % of 1000 points within 0.1 of the origin, 5 % over [-2, 2]^2.
  sim::RandomStream data_rng(6, "test/dynamics/skewed");
  Transitions all{Eigen::MatrixXd(1000, 2), Eigen::MatrixXd(1000, 1), Eigen::MatrixXd(1000, 2)};
  for (int i = 0; i < 1000; ++i) {
    const double spread = i % 20 == 0 ? 2.0 : 0.1;
    const Eigen::Vector2d s(data_rng.uniform(-spread, spread), data_rng.uniform(-spread, spread));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, data_rng.uniform(-1.0, 1.0));
    all.states.row(i) = s.transpose();
    all.actions.row(i) = u.transpose();
    all.next_states.row(i) = pendulum(s, u).transpose();
  }
  const Transitions validation = sample_transitions(pendulum, 300, 2.0, data_rng);

  sim::RandomStream filter_rng(7, "test/dynamics/filter");
  const DataFilterResult filtered = representative_subset(all.state_action_rows(), DataFilterParams{80, 50, true}, filter_rng);
  sim::RandomStream subset_rng(7, "test/dynamics/random-subset");
  const std::vector<Eigen::Index> random = random_subset(all.size(), 80, subset_rng);

  sim::RandomStream fit_rng(8, "test/dynamics/fit");
  const GpDynamicsModel on_filtered = GpDynamicsModel::fit(all.subset(filtered.kept_rows), GpFitParams{}, fit_rng);
  const GpDynamicsModel on_random = GpDynamicsModel::fit(all.subset(random), GpFitParams{}, fit_rng);
  const double filtered_error = one_step_rms_error(on_filtered, validation);
  const double random_error = one_step_rms_error(on_random, validation);
  EXPECT_LT(filtered_error, 0.5 * random_error) << filtered_error << " vs " << random_error;
}

TEST(GpDynamics, RepeatsBitForBitAndRefusesBadData) {
  auto fit_once = [] {
    sim::RandomStream data_rng(9, "test/dynamics/data");
    const Transitions train = sample_transitions(pendulum, 30, 1.0, data_rng);
    sim::RandomStream fit_rng(10, "test/dynamics/fit");
    return GpDynamicsModel::fit(train, GpFitParams{}, fit_rng);
  };
  const GpDynamicsModel a = fit_once(), b = fit_once();
  const Eigen::MatrixXd states = Eigen::MatrixXd::Constant(5, 2, 0.3), actions = Eigen::MatrixXd::Constant(5, 1, -0.2);
  const Eigen::MatrixXd pa = a.predict_batch(states, actions), pb = b.predict_batch(states, actions);
  EXPECT_EQ(std::memcmp(pa.data(), pb.data(), sizeof(double) * 10), 0);
  EXPECT_EQ(a.fit_ops(), b.fit_ops());

  Transitions bad{Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(4, 3)};
  const sim::Problems problems = bad.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "actions: expected 4 rows like states, got 3");
  EXPECT_EQ(problems[1], "next_states: expected 4 x 2 like states, got 4 x 3");
  sim::RandomStream rng(1, "x");
  EXPECT_THROW(GpDynamicsModel::fit(bad, GpFitParams{}, rng), std::invalid_argument);
}

TEST(Rollout, CountsModelWorkAndRefusesBadInput) {
  const PlantModel model(oscillator);
  const Policy hold = [](const Eigen::VectorXd&, int) { return Eigen::VectorXd::Zero(1); };
  const RolloutResult r = rollout(model, hold, regulation_reward, Eigen::Vector2d(1.0, 0.0), 25);
  EXPECT_EQ(r.states.rows(), 26);
  EXPECT_EQ(r.ops.model_predictions, 25u);
  EXPECT_EQ(r.ops.multiply_accumulates, 150u);
  Eigen::VectorXd s = Eigen::Vector2d(1.0, 0.0);
  for (int t = 0; t < 25; ++t) s = oscillator(s, Eigen::VectorXd::Zero(1));
  EXPECT_EQ((r.states.row(25).transpose() - s).norm(), 0.0);
  EXPECT_THROW(rollout(model, hold, regulation_reward, Eigen::Vector2d(1.0, 0.0), 0), std::invalid_argument);
  const Policy wrong = [](const Eigen::VectorXd&, int) { return Eigen::VectorXd::Zero(2); };
  EXPECT_THROW(rollout(model, wrong, regulation_reward, Eigen::Vector2d(1.0, 0.0), 3), std::invalid_argument);
}

// State = the last joint targets (a perfectly stiff 4-legged walker model).
class StiffJoints final : public DynamicsModel {
 public:
  Eigen::Index state_dimension() const override { return 8; }
  Eigen::Index action_dimension() const override { return 8; }
  Eigen::VectorXd predict(const Eigen::VectorXd&, const Eigen::VectorXd& targets) const override { return targets; }
  OpCounts cost_per_prediction() const override { return {}; }
};

TEST(Rollout, GaitPolicyFeedsJointTargetsPerControlStep) {
  const GaitParameters gait = trot_gait_parameters(4);
  const auto zero_reward = [](const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&) { return 0.0; };
  const RolloutResult r = rollout(StiffJoints(), gait_policy(gait, 0.005), zero_reward, Eigen::VectorXd::Zero(8), 20);
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ((r.actions.row(k).transpose() - joint_targets(gait, k * 0.005)).norm(), 0.0) << "step " << k;
  EXPECT_THROW(gait_policy(gait, 0.0), std::invalid_argument);
  GaitParameters no_legs = gait;
  no_legs.swing_phases_rad.clear();
  EXPECT_THROW(gait_policy(no_legs, 0.005), std::invalid_argument);
}

TEST(Distill, FindsAStabilisingFeedbackOnTheLearnedModel) {
  sim::RandomStream data_rng(11, "test/dynamics/data");
  const Transitions train = sample_transitions(oscillator, 60, 1.5, data_rng);
  sim::RandomStream fit_rng(12, "test/dynamics/fit");
  const GpDynamicsModel model = GpDynamicsModel::fit(train, GpFitParams{}, fit_rng);
  // u = clamp(-(k0 x + k1 v), -1, 1), gains in [0, 10]^2.
  const auto feedback = [](const Eigen::VectorXd& gains) -> Policy {
    return [gains](const Eigen::VectorXd& s, int) {
      return Eigen::VectorXd::Constant(1, std::clamp(-(gains(0) * s(0) + gains(1) * s(1)), -1.0, 1.0));
    };
  };
  const Box gain_box{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 10.0)};
  Eigen::MatrixXd starts(2, 2);
  starts << 1.0, 0.0, -0.5, 0.8;
  DistillParams params;
  params.evaluations = 20;
  params.horizon = 40;
  const DistillResult distilled =
      distill_controller(model, feedback, regulation_reward, starts, gain_box, params, sim::RandomStream(13, "test/distill"));
  EXPECT_EQ(distilled.search.scores.size(), 20u);
  EXPECT_GE(distilled.ops.model_predictions, 20u * 2u * 40u);

  // On the true plant the distilled gains beat doing nothing by a wide margin.
  const PlantModel truth(oscillator);
  const double with_gains = rollout(truth, feedback(distilled.best_parameters), regulation_reward, starts.row(0).transpose(), 40).total_reward;
  const double without = rollout(truth, feedback(Eigen::Vector2d::Zero()), regulation_reward, starts.row(0).transpose(), 40).total_reward;
  EXPECT_GT(with_gains, 0.5 * without);  // rewards are negative costs
}

}  // namespace
}  // namespace mite::locomote
