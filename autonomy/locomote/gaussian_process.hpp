#pragma once
// Gaussian-process regression with RBF or Matern 5/2 kernels (one length scale per input
// dimension), hyperparameters fitted by maximising the log marginal likelihood. The surrogate
// model of Bayesian optimisation, and a candidate dynamics model on small datasets.
#include <Eigen/Dense>
#include <optional>

#include "autonomy/locomote/nelder_mead.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

enum class KernelKind { rbf, matern52 };

// Signal and noise variances are in units of the standardised targets (the GP z-scores its
// targets), so their bounds do not depend on the scale of the problem.
struct KernelHyperparameters {
  Eigen::VectorXd length_scales;
  double signal_variance = 1.0;
  double noise_variance = 1e-4;

  sim::Problems validate() const;
};

// k(a, b) for one pair of points.
double kernel_value(KernelKind kind, const KernelHyperparameters& h, const Eigen::VectorXd& a,
                    const Eigen::VectorXd& b);

struct GpPrediction {
  Eigen::VectorXd mean;      // posterior mean of the latent function, target units
  Eigen::VectorXd variance;  // posterior variance of the latent function (no observation noise)
  OpCounts ops;
};

class GaussianProcess {
 public:
  // Conditions on `inputs` (one point per row) and `targets` with fixed hyperparameters.
  // Adds diagonal jitter if the kernel matrix is numerically not positive definite; throws
  // std::runtime_error if even the largest jitter fails.
  GaussianProcess(KernelKind kind, const KernelHyperparameters& hyperparameters, const Eigen::MatrixXd& inputs,
                  const Eigen::VectorXd& targets);

  GpPrediction predict(const Eigen::MatrixXd& queries) const;
  // The mean alone (variance left empty): n kernel evaluations per query instead of a solve.
  GpPrediction predict_mean(const Eigen::MatrixXd& queries) const;
  // Variance of a new noisy observation beyond the latent variance, in target units.
  double observation_noise_variance() const;
  // log p(standardised targets | inputs, hyperparameters).
  double log_marginal_likelihood() const { return log_marginal_likelihood_; }
  const KernelHyperparameters& hyperparameters() const { return hyperparameters_; }
  KernelKind kind() const { return kind_; }
  const OpCounts& fit_ops() const { return fit_ops_; }
  Eigen::Index size() const { return inputs_.rows(); }

 private:
  Eigen::MatrixXd cross_kernel(const Eigen::MatrixXd& queries) const;

  KernelKind kind_;
  KernelHyperparameters hyperparameters_;
  Eigen::MatrixXd inputs_;
  double target_mean_ = 0.0;
  double target_scale_ = 1.0;
  Eigen::MatrixXd cholesky_lower_;
  Eigen::VectorXd alpha_;  // K^-1 y, standardised targets
  double log_marginal_likelihood_ = 0.0;
  OpCounts fit_ops_;
};

struct GpFitParams {
  KernelKind kernel = KernelKind::matern52;
  int random_starts = 4;  // Nelder-Mead starts drawn in the log-bounds, besides the default start
  NelderMeadParams search{150, 0.1, 1e-9};
  double min_length_scale = 1e-2;
  double max_length_scale = 1e2;
  double min_signal_variance = 1e-2;
  double max_signal_variance = 1e2;
  double min_noise_variance = 1e-8;
  double max_noise_variance = 1.0;

  sim::Problems validate() const;
};

struct GpFitResult {
  GaussianProcess model;
  int likelihood_evaluations = 0;
  OpCounts ops;  // every likelihood evaluation of the search plus the final fit
};

// Maximises the log marginal likelihood over log length scales, log signal and log noise
// variance: Nelder-Mead from a default start (and `warm_start` if given) plus
// params.random_starts starts drawn from `rng`. Requires at least one row.
GpFitResult fit_gaussian_process(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets,
                                 const GpFitParams& params, sim::RandomStream& rng,
                                 const std::optional<KernelHyperparameters>& warm_start = std::nullopt);

}  // namespace mite::locomote
