#include "autonomy/locomote/rollout.hpp"

#include <stdexcept>

namespace mite::locomote {

Policy gait_policy(const GaitParameters& gait, double control_period_s) {
  sim::Problems problems = gait.validate();
  sim::require_positive(problems, "control_period_s", control_period_s);
  sim::throw_if_any(problems, "gait_policy");
  return [gait, control_period_s](const Eigen::VectorXd&, int step) {
    return joint_targets(gait, static_cast<double>(step) * control_period_s);
  };
}

RolloutResult rollout(const DynamicsModel& model, const Policy& policy, const TransitionReward& reward,
                      const Eigen::VectorXd& initial_state, int steps, double discount) {
  if (steps < 1) throw std::invalid_argument("rollout: steps: expected an integer >= 1, got " + std::to_string(steps));
  if (!(discount >= 0.0 && discount <= 1.0)) throw std::invalid_argument("rollout: discount must be in [0, 1]");
  if (initial_state.size() != model.state_dimension())
    throw std::invalid_argument("rollout: initial state dimension differs from the model");
  RolloutResult result;
  result.states.resize(steps + 1, model.state_dimension());
  result.actions.resize(steps, model.action_dimension());
  result.states.row(0) = initial_state.transpose();
  Eigen::VectorXd state = initial_state;
  double weight = 1.0;
  for (int t = 0; t < steps; ++t) {
    const Eigen::VectorXd action = policy(state, t);
    if (action.size() != model.action_dimension())
      throw std::invalid_argument("rollout: policy returned an action of the wrong dimension");
    const Eigen::VectorXd next = model.predict(state, action);
    result.total_reward += weight * reward(state, action, next);
    weight *= discount;
    result.actions.row(t) = action.transpose();
    result.states.row(t + 1) = next.transpose();
    state = next;
  }
  const auto predictions = static_cast<std::uint64_t>(steps);
  const OpCounts per = model.cost_per_prediction();
  result.ops.model_predictions = predictions;
  result.ops.multiply_accumulates = predictions * per.multiply_accumulates;
  result.ops.elementwise = predictions * per.elementwise;
  result.ops.comparisons = predictions * per.comparisons;
  return result;
}

sim::Problems DistillParams::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "evaluations", evaluations, 1);
  sim::require_at_least(problems, "horizon", horizon, 1);
  sim::require_in(problems, "discount", discount, 0.0, 1.0);
  sim::append_nested(problems, "search", search.validate());
  return problems;
}

DistillResult distill_controller(const DynamicsModel& model,
                                 const std::function<Policy(const Eigen::VectorXd& parameters)>& make_policy,
                                 const TransitionReward& reward, const Eigen::MatrixXd& initial_states,
                                 const Box& parameter_bounds, const DistillParams& params,
                                 const sim::RandomStream& rng) {
  sim::throw_if_any(params.validate(), "distill_controller");
  if (initial_states.rows() < 1) throw std::invalid_argument("distill_controller: expected at least one initial state");
  OpCounts rollout_ops;
  const Objective mean_return = [&](const Eigen::VectorXd& parameters) {
    const Policy policy = make_policy(parameters);
    double total = 0.0;
    for (Eigen::Index i = 0; i < initial_states.rows(); ++i) {
      const RolloutResult r =
          rollout(model, policy, reward, initial_states.row(i).transpose(), params.horizon, params.discount);
      total += r.total_reward;
      rollout_ops += r.ops;
    }
    return total / static_cast<double>(initial_states.rows());
  };
  DistillResult result;
  result.search = maximise(mean_return, parameter_bounds, params.evaluations, params.search, rng);
  result.best_parameters = result.search.best_point;
  result.best_mean_return = result.search.best_score;
  result.ops = result.search.ops + rollout_ops;
  return result;
}

}  // namespace mite::locomote
