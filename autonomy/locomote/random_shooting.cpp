#include "autonomy/locomote/random_shooting.hpp"

#include <stdexcept>
#include <vector>

namespace mite::locomote {

sim::Problems RandomShootingParams::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "horizon", horizon, 1);
  sim::require_at_least(problems, "candidates", candidates, 1);
  sim::require_in(problems, "discount", discount, 0.0, 1.0);
  return problems;
}

ShootingPlan plan_random_shooting(const DynamicsModel& model, const TransitionReward& reward,
                                  const Eigen::VectorXd& state, const Box& action_bounds,
                                  const RandomShootingParams& params, sim::RandomStream& rng) {
  sim::Problems problems = params.validate();
  sim::append_nested(problems, "action_bounds", action_bounds.validate());
  sim::throw_if_any(problems, "plan_random_shooting");
  if (state.size() != model.state_dimension() || action_bounds.dimensions() != model.action_dimension())
    throw std::invalid_argument("plan_random_shooting: state or action dimension differs from the model");

  const Eigen::Index a = action_bounds.dimensions();
  const int n = params.candidates;
  const int horizon = params.horizon;
  // Sequences are drawn candidate by candidate, step by step, so the draws do not depend on
  // how the rollout below is batched.
  std::vector<Eigen::MatrixXd> sequences(static_cast<std::size_t>(n), Eigen::MatrixXd(horizon, a));
  for (int c = 0; c < n; ++c)
    for (int t = 0; t < horizon; ++t) sequences[static_cast<std::size_t>(c)].row(t) = action_bounds.sample(rng).transpose();

  Eigen::MatrixXd states = state.transpose().replicate(n, 1);
  Eigen::MatrixXd actions(n, a);
  std::vector<double> returns(static_cast<std::size_t>(n), 0.0);
  double weight = 1.0;
  ShootingPlan plan;
  for (int t = 0; t < horizon; ++t) {
    for (int c = 0; c < n; ++c) actions.row(c) = sequences[static_cast<std::size_t>(c)].row(t);
    const Eigen::MatrixXd next = model.predict_batch(states, actions);
    for (int c = 0; c < n; ++c) {
      returns[static_cast<std::size_t>(c)] +=
          weight * reward(states.row(c).transpose(), actions.row(c).transpose(), next.row(c).transpose());
    }
    states = next;
    weight *= params.discount;
  }
  const auto predictions = static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(horizon);
  const OpCounts per = model.cost_per_prediction();
  plan.ops.model_predictions = predictions;
  plan.ops.multiply_accumulates = predictions * per.multiply_accumulates;
  plan.ops.elementwise = predictions * per.elementwise;
  plan.ops.comparisons = predictions * per.comparisons + static_cast<std::uint64_t>(n - 1);
  plan.reward_evaluations = predictions;

  std::size_t best = 0;
  for (std::size_t c = 1; c < returns.size(); ++c)
    if (returns[c] > returns[best]) best = c;  // ties keep the earlier candidate
  plan.actions = sequences[best];
  plan.first_action = plan.actions.row(0).transpose();
  plan.predicted_return = returns[best];
  return plan;
}

}  // namespace mite::locomote
