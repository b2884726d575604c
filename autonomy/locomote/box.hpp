#pragma once
// An axis-aligned box of parameters: the search space of Bayesian optimisation, MPC actions and
// the parametric controllers.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

struct Box {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;

  Eigen::Index dimensions() const { return lower.size(); }
  // At least one dimension, equal sizes, finite, lower < upper in every dimension.
  sim::Problems validate() const;
  bool contains(const Eigen::VectorXd& point) const;
  Eigen::VectorXd clamp(const Eigen::VectorXd& point) const;
  // Maps the box onto [0, 1]^d and back.
  Eigen::VectorXd to_unit(const Eigen::VectorXd& point) const;
  Eigen::VectorXd from_unit(const Eigen::VectorXd& unit_point) const;
  // A point drawn uniformly inside the box, one draw per dimension in order.
  Eigen::VectorXd sample(sim::RandomStream& rng) const;
};

}  // namespace mite::locomote
