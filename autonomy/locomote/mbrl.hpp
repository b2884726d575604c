#pragma once
// The learning side of the paper's Algorithm "On-Device Model-based RL", over plain data:
//   D from random actions; while improving: train model on D; distill it into a controller;
//   collect D' with the controller (the caller, in the simulator); D = f(D u D').
// The learner never runs the robot: the caller hands it each batch of transitions and applies
// the controller it returns, so data collection can take real simulated time.
#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <optional>

#include "autonomy/locomote/box.hpp"
#include "autonomy/locomote/data_filter.hpp"
#include "autonomy/locomote/dynamics_model.hpp"
#include "autonomy/locomote/gp_dynamics.hpp"
#include "autonomy/locomote/model_trainer.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "autonomy/locomote/rollout.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

struct MbrlParams {
  DataFilterParams filter;  // f(D): stored data are filtered down to filter.subset_size rows
  DistillParams distill;

  sim::Problems validate() const;
};

struct MbrlIterationReport {
  int iteration = 0;               // 0 for the model trained on the random-action data
  Eigen::Index transitions_received = 0;  // D' added since the previous iteration
  Eigen::Index transitions_aggregated = 0;  // |D u D'| before filtering
  Eigen::Index transitions_stored = 0;      // |D| the model was trained on
  bool filtered = false;
  Eigen::VectorXd controller;      // distilled controller parameters
  double predicted_return = 0.0;   // their mean return on the model
  OpCounts filter_ops;
  OpCounts training_ops;
  OpCounts distill_ops;
};

class ModelBasedLearner {
 public:
  // Throws std::invalid_argument if params, bounds or initial states report problems.
  ModelBasedLearner(const MbrlParams& params, ModelTrainer trainer,
                    std::function<Policy(const Eigen::VectorXd& parameters)> make_policy, TransitionReward reward,
                    Eigen::MatrixXd initial_states, const Box& controller_bounds, const sim::RandomStream& rng);

  // Aggregates a batch of transitions (the random-action data first, then each D').
  void add_transitions(const Transitions& batch);
  // Filters the aggregate (from the second iteration on, as Algorithm 1 trains the first model on
  // all of D), trains a model on it and distills a controller. Throws std::logic_error without data.
  MbrlIterationReport learn();

  const Transitions& stored() const { return stored_; }
  // Null before the first learn().
  const DynamicsModel* model() const { return model_.get(); }
  std::optional<Eigen::VectorXd> controller() const { return controller_; }

 private:
  MbrlParams params_;
  ModelTrainer trainer_;
  std::function<Policy(const Eigen::VectorXd&)> make_policy_;
  TransitionReward reward_;
  Eigen::MatrixXd initial_states_;
  Box controller_bounds_;
  sim::RandomStream rng_;
  Transitions stored_;
  Eigen::Index received_since_learn_ = 0;
  int iteration_ = 0;
  std::unique_ptr<DynamicsModel> model_;
  std::optional<Eigen::VectorXd> controller_;
};

}  // namespace mite::locomote
