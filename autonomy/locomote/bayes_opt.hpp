#pragma once
// Bayesian optimisation: a Gaussian-process surrogate of an expensive score (e.g. a controller's
// reward when rolled out on a learned model), expected improvement maximised over seeded random
// candidates and refined locally, all inside box bounds.
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <vector>

#include "autonomy/locomote/box.hpp"
#include "autonomy/locomote/gaussian_process.hpp"
#include "autonomy/locomote/nelder_mead.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

enum class Goal { minimise, maximise };

struct BayesOptParams {
  Goal goal = Goal::minimise;
  int initial_points = 5;         // uniform random design before the surrogate is used
  int random_candidates = 1000;   // expected improvement is evaluated on these uniform points
  int local_candidates = 200;     // and on these perturbations of the best observation
  double local_spread = 0.05;     // perturbation sigma, as a fraction of each box side
  int refine_starts = 3;          // best candidates refined by Nelder-Mead on expected improvement
  NelderMeadParams refine{60, 0.02, 1e-14};
  double exploration = 0.01;      // xi of expected improvement, in standard deviations of the scores
  GpFitParams surrogate;

  sim::Problems validate() const;
};

// Expected improvement below `best` of a Gaussian with `mean` and `sigma`, minus margin `xi`.
double expected_improvement(double mean, double sigma, double best, double xi);

class BayesianOptimiser {
 public:
  // Throws std::invalid_argument if bounds or params report problems.
  BayesianOptimiser(const Box& bounds, const BayesOptParams& params, const sim::RandomStream& rng);

  // The next point to evaluate (inside the bounds).
  Eigen::VectorXd propose();
  // Records the score of `point`; throws if the point is outside the bounds or the score not finite.
  void observe(const Eigen::VectorXd& point, double score);

  Eigen::Index observations() const { return static_cast<Eigen::Index>(scores_.size()); }
  // Best point and score by the goal; throw std::logic_error before the first observation.
  const Eigen::VectorXd& best_point() const;
  double best_score() const;
  const std::vector<Eigen::VectorXd>& points() const { return points_; }
  const std::vector<double>& scores() const { return scores_; }
  // Surrogate fitting and acquisition work so far.
  const OpCounts& ops() const { return ops_; }
  const std::optional<KernelHyperparameters>& surrogate_hyperparameters() const { return hyperparameters_; }

 private:
  double minimised(double score) const { return params_.goal == Goal::minimise ? score : -score; }

  Box bounds_;
  BayesOptParams params_;
  sim::RandomStream rng_;
  std::vector<Eigen::VectorXd> points_;
  std::vector<double> scores_;
  std::size_t best_ = 0;
  std::optional<KernelHyperparameters> hyperparameters_;
  OpCounts ops_;
};

using Objective = std::function<double(const Eigen::VectorXd&)>;

struct OptimisationResult {
  Eigen::VectorXd best_point;
  double best_score = 0.0;
  std::vector<Eigen::VectorXd> points;  // in evaluation order
  std::vector<double> scores;
  OpCounts ops;                         // optimiser work, not the objective's
};

// Runs propose/evaluate/observe `budget` times, with params.goal overridden by the function name.
OptimisationResult minimise(const Objective& objective, const Box& bounds, int budget, BayesOptParams params,
                            const sim::RandomStream& rng);
OptimisationResult maximise(const Objective& objective, const Box& bounds, int budget, BayesOptParams params,
                            const sim::RandomStream& rng);

// The baseline: `budget` uniform random points. Throws std::invalid_argument on bad bounds or budget < 1.
OptimisationResult random_search(const Objective& objective, const Box& bounds, int budget, Goal goal,
                                 sim::RandomStream& rng);

}  // namespace mite::locomote
