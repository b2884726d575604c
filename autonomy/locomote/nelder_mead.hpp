#pragma once
// Derivative-free local minimisation inside a box, used to fit GP hyperparameters and to refine
// acquisition maxima. Deterministic: no random draws, fixed operation order.
#include <Eigen/Dense>
#include <functional>

#include "sim/problems.hpp"

namespace mite::locomote {

struct NelderMeadParams {
  int max_evaluations = 200;
  double initial_step = 0.1;      // simplex edge, as a fraction of each box side
  double tolerance = 1e-10;       // stop when best and worst vertex values differ by less

  sim::Problems validate() const;
};

struct NelderMeadResult {
  Eigen::VectorXd argmin;
  double minimum = 0.0;
  int evaluations = 0;
};

// Minimises `objective` from `start`, every vertex clamped to [lower, upper].
// A non-finite objective value counts as +infinity.
NelderMeadResult nelder_mead_minimise(const std::function<double(const Eigen::VectorXd&)>& objective,
                                      const Eigen::VectorXd& start, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper, const NelderMeadParams& params);

}  // namespace mite::locomote
