#pragma once
// Rolling a controller out on a dynamics model, and distilling a model into a parametric
// controller: Bayesian optimisation over the controller's parameters, each candidate scored by
// its return on the model (the "Distill model into controller" step of the paper's Algorithm 1).
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "autonomy/locomote/bayes_opt.hpp"
#include "autonomy/locomote/box.hpp"
#include "autonomy/locomote/dynamics_model.hpp"
#include "autonomy/locomote/gait.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "autonomy/locomote/random_shooting.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

// Action for `state` at control step `step` (time-driven gaits use the step, feedback uses the state).
using Policy = std::function<Eigen::VectorXd(const Eigen::VectorXd& state, int step)>;

// The open-loop gait as a policy: at control step k, the joint targets at k * control_period_s
// (the walker's action is its joint targets). Throws std::invalid_argument on a bad gait or period.
Policy gait_policy(const GaitParameters& gait, double control_period_s);

struct RolloutResult {
  Eigen::MatrixXd states;   // (steps + 1) x state dimension, the initial state first
  Eigen::MatrixXd actions;  // steps x action dimension
  double total_reward = 0.0;
  OpCounts ops;             // model predictions at their stated cost
};

// Throws std::invalid_argument if steps < 1, discount outside [0, 1], or dimensions do not match.
RolloutResult rollout(const DynamicsModel& model, const Policy& policy, const TransitionReward& reward,
                      const Eigen::VectorXd& initial_state, int steps, double discount = 1.0);

struct DistillParams {
  int evaluations = 30;      // controller candidates scored on the model
  int horizon = 50;          // rollout steps per score
  double discount = 1.0;
  BayesOptParams search;     // goal is forced to maximise

  sim::Problems validate() const;
};

struct DistillResult {
  Eigen::VectorXd best_parameters;
  double best_mean_return = 0.0;  // over the initial states
  OptimisationResult search;
  OpCounts ops;                   // search work plus every rollout on the model
};

// Maximises the mean return over `initial_states` (one per row) of make_policy(parameters).
DistillResult distill_controller(const DynamicsModel& model,
                                 const std::function<Policy(const Eigen::VectorXd& parameters)>& make_policy,
                                 const TransitionReward& reward, const Eigen::MatrixXd& initial_states,
                                 const Box& parameter_bounds, const DistillParams& params,
                                 const sim::RandomStream& rng);

}  // namespace mite::locomote
