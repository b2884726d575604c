#include "autonomy/locomote/gaussian_process.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace mite::locomote {
namespace {

// Kernel of two points given as raw arrays, summing the scaled squared distance in index order.
double kernel_of(KernelKind kind, const KernelHyperparameters& h, const double* a, Eigen::Index a_stride,
                 const double* b, Eigen::Index b_stride) {
  const Eigen::Index d = h.length_scales.size();
  double r2 = 0.0;
  for (Eigen::Index j = 0; j < d; ++j) {
    const double diff = (a[j * a_stride] - b[j * b_stride]) / h.length_scales(j);
    r2 += diff * diff;
  }
  if (kind == KernelKind::rbf) return h.signal_variance * std::exp(-0.5 * r2);
  const double r = std::sqrt(5.0 * r2);
  return h.signal_variance * (1.0 + r + r * r / 3.0) * std::exp(-r);
}

double dot(const double* a, const double* b, Eigen::Index n) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

std::uint64_t u64(Eigen::Index v) { return static_cast<std::uint64_t>(v); }

}  // namespace

sim::Problems KernelHyperparameters::validate() const {
  sim::Problems problems;
  if (length_scales.size() == 0) problems.push_back("length_scales: expected at least one length scale, got none");
  for (Eigen::Index j = 0; j < length_scales.size(); ++j)
    sim::require_positive(problems, "length_scales/" + std::to_string(j), length_scales(j));
  sim::require_positive(problems, "signal_variance", signal_variance);
  sim::require_positive(problems, "noise_variance", noise_variance);
  return problems;
}

double kernel_value(KernelKind kind, const KernelHyperparameters& h, const Eigen::VectorXd& a,
                    const Eigen::VectorXd& b) {
  if (a.size() != h.length_scales.size() || b.size() != h.length_scales.size())
    throw std::invalid_argument("kernel_value: point dimension differs from the length scales");
  return kernel_of(kind, h, a.data(), 1, b.data(), 1);
}

GaussianProcess::GaussianProcess(KernelKind kind, const KernelHyperparameters& hyperparameters,
                                 const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets)
    : kind_(kind), hyperparameters_(hyperparameters), inputs_(inputs) {
  sim::throw_if_any(hyperparameters.validate(), "GaussianProcess");
  const Eigen::Index n = inputs.rows();
  const Eigen::Index d = inputs.cols();
  if (n == 0) throw std::invalid_argument("GaussianProcess: expected at least one data point");
  if (targets.size() != n) throw std::invalid_argument("GaussianProcess: one target per input row expected");
  if (hyperparameters.length_scales.size() != d)
    throw std::invalid_argument("GaussianProcess: one length scale per input column expected");

  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) sum += targets(i);
  target_mean_ = sum / static_cast<double>(n);
  double squares = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) squares += (targets(i) - target_mean_) * (targets(i) - target_mean_);
  const double deviation = std::sqrt(squares / static_cast<double>(n));
  target_scale_ = deviation > 1e-12 * std::max(1.0, std::abs(target_mean_)) ? deviation : 1.0;
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) y(i) = (targets(i) - target_mean_) / target_scale_;

  Eigen::MatrixXd kernel(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k <= i; ++k) {
      const double value = kernel_of(kind_, hyperparameters_, inputs_.data() + i, n, inputs_.data() + k, n);
      kernel(i, k) = value;
      kernel(k, i) = value;
    }
  }
  fit_ops_.multiply_accumulates += u64(n * (n + 1) / 2 * d);
  fit_ops_.elementwise += u64(n * (n + 1) / 2 * (d + 1));

  // Jitter grows tenfold until the factorisation succeeds, bounded so a broken matrix fails loudly.
  double jitter = 0.0;
  for (;;) {
    Eigen::MatrixXd jittered = kernel;
    for (Eigen::Index i = 0; i < n; ++i) jittered(i, i) += hyperparameters_.noise_variance + jitter;
    Eigen::LLT<Eigen::MatrixXd> llt(jittered);
    fit_ops_.multiply_accumulates += u64(n * n * n / 6 + n * n);
    if (llt.info() == Eigen::Success) {
      cholesky_lower_ = llt.matrixL();
      break;
    }
    jitter = jitter == 0.0 ? 1e-10 * hyperparameters_.signal_variance : jitter * 10.0;
    if (jitter > 1e-3 * hyperparameters_.signal_variance)
      throw std::runtime_error("GaussianProcess: kernel matrix is not positive definite even with jitter");
  }
  hyperparameters_.noise_variance += jitter;

  alpha_ = cholesky_lower_.triangularView<Eigen::Lower>().solve(y);
  alpha_ = cholesky_lower_.transpose().triangularView<Eigen::Upper>().solve(alpha_);
  fit_ops_.multiply_accumulates += u64(n * n + n);

  double log_det_half = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) log_det_half += std::log(cholesky_lower_(i, i));
  fit_ops_.elementwise += u64(n);
  log_marginal_likelihood_ = -0.5 * dot(y.data(), alpha_.data(), n) - log_det_half -
                             0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi);
}

Eigen::MatrixXd GaussianProcess::cross_kernel(const Eigen::MatrixXd& queries) const {
  const Eigen::Index n = inputs_.rows();
  const Eigen::Index m = queries.rows();
  if (queries.cols() != inputs_.cols())
    throw std::invalid_argument("GaussianProcess::predict: query dimension differs from inputs");
  Eigen::MatrixXd cross(n, m);
  for (Eigen::Index q = 0; q < m; ++q)
    for (Eigen::Index i = 0; i < n; ++i)
      cross(i, q) = kernel_of(kind_, hyperparameters_, inputs_.data() + i, n, queries.data() + q, m);
  return cross;
}

GpPrediction GaussianProcess::predict_mean(const Eigen::MatrixXd& queries) const {
  const Eigen::Index n = inputs_.rows();
  const Eigen::Index d = inputs_.cols();
  const Eigen::Index m = queries.rows();
  const Eigen::MatrixXd cross = cross_kernel(queries);
  GpPrediction out;
  out.mean.resize(m);
  for (Eigen::Index q = 0; q < m; ++q)
    out.mean(q) = target_mean_ + target_scale_ * dot(cross.col(q).data(), alpha_.data(), n);
  out.ops.multiply_accumulates = u64(m * n * d + m * n);
  out.ops.elementwise = u64(m * n * (d + 1));
  return out;
}

GpPrediction GaussianProcess::predict(const Eigen::MatrixXd& queries) const {
  const Eigen::Index n = inputs_.rows();
  const Eigen::Index d = inputs_.cols();
  const Eigen::Index m = queries.rows();
  const Eigen::MatrixXd cross = cross_kernel(queries);
  const Eigen::MatrixXd whitened = cholesky_lower_.triangularView<Eigen::Lower>().solve(cross);

  GpPrediction out;
  out.mean.resize(m);
  out.variance.resize(m);
  const double scale2 = target_scale_ * target_scale_;
  for (Eigen::Index q = 0; q < m; ++q) {
    out.mean(q) = target_mean_ + target_scale_ * dot(cross.col(q).data(), alpha_.data(), n);
    const double explained = dot(whitened.col(q).data(), whitened.col(q).data(), n);
    out.variance(q) = std::max(0.0, hyperparameters_.signal_variance - explained) * scale2;
  }
  out.ops.multiply_accumulates = u64(m * n * d + m * n * n / 2 + 2 * m * n);
  out.ops.elementwise = u64(m * n * (d + 1));
  return out;
}

double GaussianProcess::observation_noise_variance() const {
  return hyperparameters_.noise_variance * target_scale_ * target_scale_;
}

sim::Problems GpFitParams::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "random_starts", random_starts, 0);
  sim::append_nested(problems, "search", search.validate());
  sim::require_positive(problems, "min_length_scale", min_length_scale);
  sim::require_positive(problems, "min_signal_variance", min_signal_variance);
  sim::require_positive(problems, "min_noise_variance", min_noise_variance);
  sim::require_in(problems, "max_length_scale", max_length_scale, min_length_scale, 1e12);
  sim::require_in(problems, "max_signal_variance", max_signal_variance, min_signal_variance, 1e12);
  sim::require_in(problems, "max_noise_variance", max_noise_variance, min_noise_variance, 1e12);
  return problems;
}

GpFitResult fit_gaussian_process(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets,
                                 const GpFitParams& params, sim::RandomStream& rng,
                                 const std::optional<KernelHyperparameters>& warm_start) {
  sim::throw_if_any(params.validate(), "fit_gaussian_process");
  if (inputs.rows() == 0) throw std::invalid_argument("fit_gaussian_process: expected at least one data point");
  const Eigen::Index d = inputs.cols();

  // Search space: log length scales, then log signal variance, then log noise variance.
  Eigen::VectorXd lower(d + 2), upper(d + 2);
  lower.head(d).setConstant(std::log(params.min_length_scale));
  upper.head(d).setConstant(std::log(params.max_length_scale));
  lower(d) = std::log(params.min_signal_variance);
  upper(d) = std::log(params.max_signal_variance);
  lower(d + 1) = std::log(params.min_noise_variance);
  upper(d + 1) = std::log(params.max_noise_variance);

  auto unpack = [&](const Eigen::VectorXd& theta) {
    KernelHyperparameters h;
    h.length_scales = theta.head(d).array().exp();
    h.signal_variance = std::exp(theta(d));
    h.noise_variance = std::exp(theta(d + 1));
    return h;
  };
  auto pack = [&](const KernelHyperparameters& h) {
    Eigen::VectorXd theta(d + 2);
    theta.head(d) = h.length_scales.array().log();
    theta(d) = std::log(h.signal_variance);
    theta(d + 1) = std::log(h.noise_variance);
    return theta.cwiseMax(lower).cwiseMin(upper).eval();
  };

  std::vector<Eigen::VectorXd> starts;
  {
    // Default: half of each input's span as length scale, unit signal, small noise.
    KernelHyperparameters h;
    h.length_scales.resize(d);
    for (Eigen::Index j = 0; j < d; ++j) {
      const double span = inputs.col(j).maxCoeff() - inputs.col(j).minCoeff();
      h.length_scales(j) = span > 0.0 ? 0.5 * span : 1.0;
    }
    h.signal_variance = 1.0;
    h.noise_variance = 1e-3;
    starts.push_back(pack(h));
  }
  if (warm_start && warm_start->length_scales.size() == d && warm_start->validate().empty())
    starts.push_back(pack(*warm_start));
  for (int s = 0; s < params.random_starts; ++s) {
    Eigen::VectorXd theta(d + 2);
    for (Eigen::Index j = 0; j < d + 2; ++j) theta(j) = rng.uniform(lower(j), upper(j));
    starts.push_back(theta);
  }

  OpCounts search_ops;
  int evaluations = 0;
  auto negative_lml = [&](const Eigen::VectorXd& theta) {
    ++evaluations;
    try {
      const GaussianProcess gp(params.kernel, unpack(theta), inputs, targets);
      search_ops += gp.fit_ops();
      return -gp.log_marginal_likelihood();
    } catch (const std::runtime_error&) {
      return std::numeric_limits<double>::infinity();
    }
  };

  Eigen::VectorXd best_theta = starts.front();
  double best_value = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& start : starts) {
    const NelderMeadResult local = nelder_mead_minimise(negative_lml, start, lower, upper, params.search);
    if (local.minimum < best_value) {
      best_value = local.minimum;
      best_theta = local.argmin;
    }
  }

  GaussianProcess model(params.kernel, unpack(best_theta), inputs, targets);
  OpCounts ops = search_ops + model.fit_ops();
  return GpFitResult{std::move(model), evaluations, ops};
}

}  // namespace mite::locomote
