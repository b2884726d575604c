#include "autonomy/locomote/mbrl.hpp"

#include <stdexcept>
#include <utility>

namespace mite::locomote {
namespace {

Transitions concatenate(const Transitions& a, const Transitions& b) {
  if (a.size() == 0) return b;
  Transitions out{Eigen::MatrixXd(a.size() + b.size(), a.states.cols()),
                  Eigen::MatrixXd(a.size() + b.size(), a.actions.cols()),
                  Eigen::MatrixXd(a.size() + b.size(), a.next_states.cols())};
  out.states << a.states, b.states;
  out.actions << a.actions, b.actions;
  out.next_states << a.next_states, b.next_states;
  return out;
}

}  // namespace

sim::Problems MbrlParams::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "filter", filter.validate());
  sim::append_nested(problems, "distill", distill.validate());
  return problems;
}

ModelBasedLearner::ModelBasedLearner(const MbrlParams& params, ModelTrainer trainer,
                                     std::function<Policy(const Eigen::VectorXd& parameters)> make_policy,
                                     TransitionReward reward, Eigen::MatrixXd initial_states,
                                     const Box& controller_bounds, const sim::RandomStream& rng)
    : params_(params), trainer_(std::move(trainer)), make_policy_(std::move(make_policy)), reward_(std::move(reward)),
      initial_states_(std::move(initial_states)), controller_bounds_(controller_bounds), rng_(rng) {
  sim::Problems problems = params.validate();
  sim::append_nested(problems, "controller_bounds", controller_bounds.validate());
  if (initial_states_.rows() < 1) problems.push_back("initial_states: expected at least one state, got none");
  sim::throw_if_any(problems, "ModelBasedLearner");
}

void ModelBasedLearner::add_transitions(const Transitions& batch) {
  sim::throw_if_any(batch.validate(), "ModelBasedLearner::add_transitions");
  if (stored_.size() > 0 && (batch.states.cols() != stored_.states.cols() || batch.actions.cols() != stored_.actions.cols()))
    throw std::invalid_argument("ModelBasedLearner::add_transitions: batch widths differ from the stored data");
  stored_ = concatenate(stored_, batch);
  received_since_learn_ += batch.size();
}

MbrlIterationReport ModelBasedLearner::learn() {
  if (stored_.size() == 0) throw std::logic_error("ModelBasedLearner::learn: no transitions yet");
  MbrlIterationReport report;
  report.iteration = iteration_;
  report.transitions_received = received_since_learn_;
  report.transitions_aggregated = stored_.size();
  if (iteration_ > 0 && stored_.size() > params_.filter.subset_size) {
    const DataFilterResult kept = representative_subset(stored_.state_action_rows(), params_.filter, rng_);
    stored_ = stored_.subset(kept.kept_rows);
    report.filtered = true;
    report.filter_ops = kept.ops;
  }
  report.transitions_stored = stored_.size();

  model_ = trainer_(stored_, rng_, report.training_ops);
  // The search gets its own stream, seeded from ours, so its draws never replay the learner's.
  const sim::RandomStream search_rng(rng_.next_u64(), "locomote/mbrl/distill");
  const DistillResult distilled =
      distill_controller(*model_, make_policy_, reward_, initial_states_, controller_bounds_, params_.distill, search_rng);
  controller_ = distilled.best_parameters;
  report.controller = distilled.best_parameters;
  report.predicted_return = distilled.best_mean_return;
  report.distill_ops = distilled.ops;
  received_since_learn_ = 0;
  ++iteration_;
  return report;
}

}  // namespace mite::locomote
