#pragma once
// The learned dynamics model of the paper's Algorithm 1: s' = s + g(s, a), g an MLP (autonomy/nn)
// on standardised (state, action) inputs predicting standardised deltas, trained with Adam on a
// mean-squared error, or with a Gaussian head (mean and log variance) on the negative log
// likelihood; an ensemble of M independently initialised (optionally bootstrapped) members whose
// spread says where the model does not know.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "autonomy/locomote/dynamics_model.hpp"
#include "autonomy/locomote/gp_dynamics.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "sim/problems.hpp"
#include "autonomy/locomote/standardise.hpp"
#include "autonomy/nn/layers.hpp"
#include "autonomy/nn/safetensors.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

struct MlpDynamicsParams {
  std::vector<int> hidden_units = {64, 64};  // ReLU after each hidden layer
  int ensemble_size = 5;                     // M
  int epochs = 50;
  int batch_size = 32;
  bool bootstrap = true;                     // each member trains on a resample of the data
  double learning_rate = 1e-3;               // Adam
  double weight_decay = 0.0;                 // Adam's L2 term
  bool probabilistic = false;                // Gaussian head trained on NLL instead of MSE
  // Bounds of the head's log variance, in standardised delta units; outside them the variance is
  // clamped and the log-variance gradient is zero, so a member cannot buy likelihood by collapsing it.
  double min_log_variance = -10.0;
  double max_log_variance = 1.0;

  sim::Problems validate() const;
};

class MlpDynamicsEnsemble final : public DynamicsModel {
 public:
  // Throws std::invalid_argument if the data or params report problems.
  static MlpDynamicsEnsemble train(const Transitions& data, const MlpDynamicsParams& params, sim::RandomStream& rng);
  // The whole model in one safetensors file: each member's layers as "member.K.<state name>"
  // (float32), the standardisations and settings as exact metadata. A loaded model predicts
  // bit for bit what the saved one did. load() throws std::invalid_argument naming the file.
  nn::SafetensorsFile to_safetensors() const;
  static MlpDynamicsEnsemble from_safetensors(const nn::SafetensorsFile& file, const std::string& source);
  void save(const std::string& path) const;
  static MlpDynamicsEnsemble load(const std::string& path);

  MlpDynamicsEnsemble(MlpDynamicsEnsemble&&) noexcept;
  MlpDynamicsEnsemble& operator=(MlpDynamicsEnsemble&&) noexcept;
  ~MlpDynamicsEnsemble() override;

  Eigen::Index state_dimension() const override { return state_dimension_; }
  Eigen::Index action_dimension() const override { return action_dimension_; }
  // The members' mean prediction.
  Eigen::VectorXd predict(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const override;
  Eigen::MatrixXd predict_batch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const override;
  OpCounts cost_per_prediction() const override;

  // Each member's prediction, member order.
  std::vector<Eigen::MatrixXd> member_predictions(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;
  // Per row and state value, the standard deviation of the members' predictions.
  Eigen::MatrixXd ensemble_spread(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;
  // Per row and state value, the variance of the next state: the members' spread squared plus,
  // with a Gaussian head, the mean of the members' predicted variances.
  Eigen::MatrixXd predictive_variance(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;
  bool probabilistic() const { return probabilistic_; }

  int ensemble_size() const { return static_cast<int>(members_.size()); }
  // Forward, backward, loss and Adam work of the whole training.
  const OpCounts& training_ops() const { return training_ops_; }
  // Mean per-value loss of each epoch, per member: squared error, or NLL without its constant.
  const std::vector<std::vector<double>>& epoch_losses() const { return epoch_losses_; }

 private:
  MlpDynamicsEnsemble() = default;
  void set_forward_cost(nn::Sequential& member);
  Eigen::MatrixXf standardised_inputs(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;
  struct MemberOutput {
    Eigen::MatrixXd next_states;
    Eigen::MatrixXd variance;  // empty without a Gaussian head; state units squared
  };
  std::vector<MemberOutput> run_members(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;
  Eigen::MatrixXd variance_over_members(const std::vector<MemberOutput>& members, bool with_head_variance) const;

  Eigen::Index state_dimension_ = 0;
  Eigen::Index action_dimension_ = 0;
  bool probabilistic_ = false;
  double min_log_variance_ = 0.0;
  double max_log_variance_ = 0.0;
  Standardiser inputs_;
  Standardiser deltas_;
  // Layers keep per-call scratch even in inference mode, hence pointers from const methods.
  std::vector<std::unique_ptr<nn::Sequential>> members_;
  OpCounts forward_cost_;  // one member, one sample
  OpCounts training_ops_;
  std::vector<std::vector<double>> epoch_losses_;
};

}  // namespace mite::locomote
