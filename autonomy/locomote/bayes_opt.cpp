#include "autonomy/locomote/bayes_opt.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace mite::locomote {

sim::Problems BayesOptParams::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "initial_points", initial_points, 1);
  sim::require_at_least(problems, "random_candidates", random_candidates, 1);
  sim::require_at_least(problems, "local_candidates", local_candidates, 0);
  sim::require_in(problems, "local_spread", local_spread, 0.0, 1.0);
  sim::require_at_least(problems, "refine_starts", refine_starts, 0);
  if (refine_starts > random_candidates + local_candidates) {
    problems.push_back("refine_starts: expected at most random_candidates + local_candidates (" +
                       std::to_string(random_candidates + local_candidates) + "), got " +
                       std::to_string(refine_starts));
  }
  sim::append_nested(problems, "refine", refine.validate());
  sim::require_non_negative(problems, "exploration", exploration);
  sim::append_nested(problems, "surrogate", surrogate.validate());
  return problems;
}

double expected_improvement(double mean, double sigma, double best, double xi) {
  const double improvement = best - mean - xi;
  if (!(sigma > 1e-12)) return std::max(improvement, 0.0);
  const double z = improvement / sigma;
  const double cdf = 0.5 * std::erfc(-z / std::numbers::sqrt2);
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
  return improvement * cdf + sigma * pdf;
}

BayesianOptimiser::BayesianOptimiser(const Box& bounds, const BayesOptParams& params, const sim::RandomStream& rng)
    : bounds_(bounds), params_(params), rng_(rng) {
  sim::Problems problems;
  sim::append_nested(problems, "bounds", bounds.validate());
  const sim::Problems own = params.validate();
  problems.insert(problems.end(), own.begin(), own.end());
  sim::throw_if_any(problems, "BayesianOptimiser");
}

const Eigen::VectorXd& BayesianOptimiser::best_point() const {
  if (points_.empty()) throw std::logic_error("BayesianOptimiser::best_point: nothing observed yet");
  return points_[best_];
}

double BayesianOptimiser::best_score() const {
  if (scores_.empty()) throw std::logic_error("BayesianOptimiser::best_score: nothing observed yet");
  return scores_[best_];
}

void BayesianOptimiser::observe(const Eigen::VectorXd& point, double score) {
  if (!bounds_.contains(point)) throw std::invalid_argument("BayesianOptimiser::observe: point outside the bounds");
  if (!std::isfinite(score)) throw std::invalid_argument("BayesianOptimiser::observe: score must be finite");
  points_.push_back(point);
  scores_.push_back(score);
  if (minimised(score) < minimised(scores_[best_])) best_ = scores_.size() - 1;
}

Eigen::VectorXd BayesianOptimiser::propose() {
  const Eigen::Index d = bounds_.dimensions();
  const auto n = static_cast<Eigen::Index>(points_.size());
  if (n < params_.initial_points) return bounds_.sample(rng_);

  // The surrogate works in the unit cube on minimised scores.
  Eigen::MatrixXd inputs(n, d);
  Eigen::VectorXd targets(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    inputs.row(i) = bounds_.to_unit(points_[static_cast<std::size_t>(i)]).transpose();
    targets(i) = minimised(scores_[static_cast<std::size_t>(i)]);
  }
  GpFitResult fit = fit_gaussian_process(inputs, targets, params_.surrogate, rng_, hyperparameters_);
  ops_ += fit.ops;
  hyperparameters_ = fit.model.hyperparameters();
  const GaussianProcess& gp = fit.model;

  const double best = minimised(scores_[best_]);
  double spread = 0.0;
  {
    double mean = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) mean += targets(i);
    mean /= static_cast<double>(n);
    for (Eigen::Index i = 0; i < n; ++i) spread += (targets(i) - mean) * (targets(i) - mean);
    spread = std::sqrt(spread / static_cast<double>(n));
  }
  const double xi = params_.exploration * spread;
  auto acquisition = [&](const Eigen::MatrixXd& unit_points) {
    const GpPrediction p = gp.predict(unit_points);
    ops_ += p.ops;
    ops_.elementwise += static_cast<std::uint64_t>(4 * unit_points.rows());
    Eigen::VectorXd ei(unit_points.rows());
    for (Eigen::Index q = 0; q < unit_points.rows(); ++q)
      ei(q) = expected_improvement(p.mean(q), std::sqrt(p.variance(q)), best, xi);
    return ei;
  };

  const int total = params_.random_candidates + params_.local_candidates;
  Eigen::MatrixXd candidates(total, d);
  const Eigen::VectorXd incumbent = bounds_.to_unit(points_[best_]);
  for (int c = 0; c < params_.random_candidates; ++c)
    for (Eigen::Index j = 0; j < d; ++j) candidates(c, j) = rng_.uniform01();
  for (int c = params_.random_candidates; c < total; ++c)
    for (Eigen::Index j = 0; j < d; ++j)
      candidates(c, j) = std::clamp(incumbent(j) + rng_.normal(0.0, params_.local_spread), 0.0, 1.0);
  const Eigen::VectorXd ei = acquisition(candidates);

  std::vector<int> order(static_cast<std::size_t>(total));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ei(a) > ei(b); });
  ops_.comparisons += static_cast<std::uint64_t>(total) * static_cast<std::uint64_t>(std::log2(total) + 1);

  Eigen::VectorXd chosen = candidates.row(order.front()).transpose();
  double chosen_ei = ei(order.front());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(d), one = Eigen::VectorXd::Ones(d);
  auto negative_ei = [&](const Eigen::VectorXd& u) { return -acquisition(u.transpose())(0); };
  for (int s = 0; s < params_.refine_starts; ++s) {
    const Eigen::VectorXd start = candidates.row(order[static_cast<std::size_t>(s)]).transpose();
    const NelderMeadResult local = nelder_mead_minimise(negative_ei, start, zero, one, params_.refine);
    if (-local.minimum > chosen_ei) {
      chosen_ei = -local.minimum;
      chosen = local.argmin;
    }
  }
  // No expected improvement anywhere (the surrogate is certain): explore instead.
  if (!(chosen_ei > 0.0)) return bounds_.sample(rng_);
  return bounds_.clamp(bounds_.from_unit(chosen));
}

namespace {

OptimisationResult run(const Objective& objective, const Box& bounds, int budget, const BayesOptParams& params,
                       const sim::RandomStream& rng) {
  if (budget < 1) throw std::invalid_argument("budget: expected an integer >= 1, got " + std::to_string(budget));
  BayesianOptimiser optimiser(bounds, params, rng);
  for (int i = 0; i < budget; ++i) {
    const Eigen::VectorXd x = optimiser.propose();
    optimiser.observe(x, objective(x));
  }
  return OptimisationResult{optimiser.best_point(), optimiser.best_score(), optimiser.points(), optimiser.scores(),
                            optimiser.ops()};
}

}  // namespace

OptimisationResult minimise(const Objective& objective, const Box& bounds, int budget, BayesOptParams params,
                            const sim::RandomStream& rng) {
  params.goal = Goal::minimise;
  return run(objective, bounds, budget, params, rng);
}

OptimisationResult maximise(const Objective& objective, const Box& bounds, int budget, BayesOptParams params,
                            const sim::RandomStream& rng) {
  params.goal = Goal::maximise;
  return run(objective, bounds, budget, params, rng);
}

OptimisationResult random_search(const Objective& objective, const Box& bounds, int budget, Goal goal,
                                 sim::RandomStream& rng) {
  sim::throw_if_any(bounds.validate(), "random_search: bounds");
  if (budget < 1) throw std::invalid_argument("budget: expected an integer >= 1, got " + std::to_string(budget));
  OptimisationResult result;
  for (int i = 0; i < budget; ++i) {
    const Eigen::VectorXd x = bounds.sample(rng);
    const double score = objective(x);
    result.points.push_back(x);
    result.scores.push_back(score);
    const bool better = goal == Goal::minimise ? score < result.best_score : score > result.best_score;
    if (i == 0 || better) {
      result.best_point = x;
      result.best_score = score;
    }
  }
  return result;
}

}  // namespace mite::locomote
