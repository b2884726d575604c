#include "autonomy/locomote/gp_dynamics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mite::locomote {

sim::Problems Transitions::validate() const {
  sim::Problems problems;
  if (states.rows() == 0) problems.push_back("states: expected at least one transition, got none");
  if (actions.rows() != states.rows())
    problems.push_back("actions: expected " + std::to_string(states.rows()) + " rows like states, got " +
                       std::to_string(actions.rows()));
  if (next_states.rows() != states.rows() || next_states.cols() != states.cols())
    problems.push_back("next_states: expected " + std::to_string(states.rows()) + " x " + std::to_string(states.cols()) +
                       " like states, got " + std::to_string(next_states.rows()) + " x " +
                       std::to_string(next_states.cols()));
  if (!states.allFinite()) problems.push_back("states: expected finite values");
  if (!actions.allFinite()) problems.push_back("actions: expected finite values");
  if (!next_states.allFinite()) problems.push_back("next_states: expected finite values");
  return problems;
}

Eigen::MatrixXd Transitions::state_action_rows() const {
  Eigen::MatrixXd rows(states.rows(), states.cols() + actions.cols());
  rows << states, actions;
  return rows;
}

Transitions Transitions::subset(const std::vector<Eigen::Index>& rows) const {
  Transitions out{Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), states.cols()),
                  Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), actions.cols()),
                  Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), next_states.cols())};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r] < 0 || rows[r] >= states.rows()) throw std::out_of_range("Transitions::subset: row out of range");
    const auto i = static_cast<Eigen::Index>(r);
    out.states.row(i) = states.row(rows[r]);
    out.actions.row(i) = actions.row(rows[r]);
    out.next_states.row(i) = next_states.row(rows[r]);
  }
  return out;
}

GpDynamicsModel::GpDynamicsModel(Standardiser inputs, std::vector<GaussianProcess> deltas,
                                 Eigen::Index action_dimension, OpCounts fit_ops)
    : inputs_(std::move(inputs)), deltas_(std::move(deltas)), action_dimension_(action_dimension),
      fit_ops_(fit_ops) {}

GpDynamicsModel GpDynamicsModel::fit(const Transitions& data, const GpFitParams& params, sim::RandomStream& rng) {
  sim::Problems problems;
  sim::append_nested(problems, "data", data.validate());
  sim::append_nested(problems, "params", params.validate());
  sim::throw_if_any(problems, "GpDynamicsModel::fit");
  const Eigen::MatrixXd raw = data.state_action_rows();
  Standardiser standardiser = fit_standardiser(raw);
  const Eigen::MatrixXd inputs = standardiser.apply(raw);
  OpCounts ops;
  ops.multiply_accumulates += static_cast<std::uint64_t>(raw.size());
  ops.elementwise += static_cast<std::uint64_t>(2 * raw.size());
  std::vector<GaussianProcess> deltas;
  for (Eigen::Index j = 0; j < data.states.cols(); ++j) {
    const Eigen::VectorXd delta = data.next_states.col(j) - data.states.col(j);
    GpFitResult fit = fit_gaussian_process(inputs, delta, params, rng);
    ops += fit.ops;
    deltas.push_back(std::move(fit.model));
  }
  return GpDynamicsModel(std::move(standardiser), std::move(deltas), data.actions.cols(), ops);
}

Eigen::MatrixXd GpDynamicsModel::standardised_queries(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
  if (states.rows() != actions.rows() || states.cols() != state_dimension() || actions.cols() != action_dimension_)
    throw std::invalid_argument("GpDynamicsModel: state or action dimension differs from the fitted data");
  Eigen::MatrixXd raw(states.rows(), states.cols() + actions.cols());
  raw << states, actions;
  return inputs_.apply(raw);
}

Eigen::MatrixXd GpDynamicsModel::predict_batch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
  const Eigen::MatrixXd queries = standardised_queries(states, actions);
  Eigen::MatrixXd next = states;
  for (std::size_t j = 0; j < deltas_.size(); ++j)
    next.col(static_cast<Eigen::Index>(j)) += deltas_[j].predict_mean(queries).mean;
  return next;
}

Eigen::VectorXd GpDynamicsModel::predict(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const {
  return predict_batch(state.transpose(), action.transpose()).row(0).transpose();
}

Eigen::MatrixXd GpDynamicsModel::predictive_variance(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
  const Eigen::MatrixXd queries = standardised_queries(states, actions);
  Eigen::MatrixXd variance(states.rows(), state_dimension());
  for (std::size_t j = 0; j < deltas_.size(); ++j)
    variance.col(static_cast<Eigen::Index>(j)) = deltas_[j].predict(queries).variance;
  return variance;
}

OpCounts GpDynamicsModel::cost_per_prediction() const {
  OpCounts per;
  const auto d = static_cast<std::uint64_t>(inputs_.features());
  per.multiply_accumulates += d;  // standardising the query
  per.elementwise += d;
  for (const GaussianProcess& gp : deltas_) {
    const auto n = static_cast<std::uint64_t>(gp.size());
    per.multiply_accumulates += n * d + n;
    per.elementwise += n * (d + 1);
  }
  return per;
}

}  // namespace mite::locomote
