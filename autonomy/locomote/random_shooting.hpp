#pragma once
// Random-shooting model-predictive control: sample action sequences uniformly in the action box,
// roll each out on the model, keep the sequence with the highest discounted reward. The costly
// alternative to a distilled parametric controller that the paper contrasts BO with.
#include <Eigen/Dense>
#include <cstdint>
#include <functional>

#include "autonomy/locomote/box.hpp"
#include "autonomy/locomote/dynamics_model.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

// Reward of one transition.
using TransitionReward =
    std::function<double(const Eigen::VectorXd& state, const Eigen::VectorXd& action, const Eigen::VectorXd& next_state)>;

struct RandomShootingParams {
  int horizon = 10;        // steps per rolled-out sequence
  int candidates = 500;    // sequences sampled per plan
  double discount = 1.0;   // reward at step t is weighted by discount^t

  sim::Problems validate() const;
};

struct ShootingPlan {
  Eigen::VectorXd first_action;   // the action to apply now
  Eigen::MatrixXd actions;        // horizon x action dimension, the best sequence
  double predicted_return = 0.0;  // its discounted reward on the model
  std::uint64_t reward_evaluations = 0;
  OpCounts ops;                   // model predictions (and their stated cost) plus comparisons
};

// Throws std::invalid_argument on bad params or bounds, or on dimensions that do not match the model.
ShootingPlan plan_random_shooting(const DynamicsModel& model, const TransitionReward& reward,
                                  const Eigen::VectorXd& state, const Box& action_bounds,
                                  const RandomShootingParams& params, sim::RandomStream& rng);

}  // namespace mite::locomote
