#pragma once
// A learned dynamics model s' = s + g(s, a) with one Gaussian process per state dimension on
// standardised (state, action) inputs. Suited to the small, filtered datasets of on-device
// learning (the paper notes the filter carries over to GPs); the MLP ensemble is the other kind.
#include <Eigen/Dense>
#include <vector>

#include "autonomy/locomote/dynamics_model.hpp"
#include "autonomy/locomote/gaussian_process.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "autonomy/locomote/standardise.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

// Transitions, one per row: states and next_states share a width, actions have their own.
struct Transitions {
  Eigen::MatrixXd states;
  Eigen::MatrixXd actions;
  Eigen::MatrixXd next_states;

  Eigen::Index size() const { return states.rows(); }
  // Non-empty, same row counts, next_states as wide as states, all values finite.
  sim::Problems validate() const;
  // (state, action) side by side: the rows the data filter clusters.
  Eigen::MatrixXd state_action_rows() const;
  Transitions subset(const std::vector<Eigen::Index>& rows) const;
};

class GpDynamicsModel final : public DynamicsModel {
 public:
  // Fits each state dimension's delta with its own hyperparameters (params.kernel etc.).
  // Throws std::invalid_argument if the data or params report problems.
  static GpDynamicsModel fit(const Transitions& data, const GpFitParams& params, sim::RandomStream& rng);

  Eigen::Index state_dimension() const override { return static_cast<Eigen::Index>(deltas_.size()); }
  Eigen::Index action_dimension() const override { return action_dimension_; }
  Eigen::VectorXd predict(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const override;
  Eigen::MatrixXd predict_batch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const override;
  OpCounts cost_per_prediction() const override;
  // Posterior variance of each predicted next-state component (rows as predict_batch).
  Eigen::MatrixXd predictive_variance(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;

  const OpCounts& fit_ops() const { return fit_ops_; }
  const std::vector<GaussianProcess>& per_dimension() const { return deltas_; }

 private:
  GpDynamicsModel(Standardiser inputs, std::vector<GaussianProcess> deltas, Eigen::Index action_dimension,
                  OpCounts fit_ops);
  Eigen::MatrixXd standardised_queries(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;

  Standardiser inputs_;
  std::vector<GaussianProcess> deltas_;
  Eigen::Index action_dimension_;
  OpCounts fit_ops_;
};

}  // namespace mite::locomote
