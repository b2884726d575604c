#include "autonomy/locomote/box.hpp"

#include <cmath>
#include <stdexcept>

namespace mite::locomote {

sim::Problems Box::validate() const {
  sim::Problems problems;
  if (lower.size() == 0) problems.push_back("lower: expected at least one dimension, got none");
  if (upper.size() != lower.size()) {
    problems.push_back("upper: expected " + std::to_string(lower.size()) + " values like lower, got " +
                       std::to_string(upper.size()));
    return problems;
  }
  for (Eigen::Index j = 0; j < lower.size(); ++j)
    sim::require_ordered(problems, "lower/" + std::to_string(j), lower(j), "upper/" + std::to_string(j), upper(j));
  return problems;
}

bool Box::contains(const Eigen::VectorXd& point) const {
  return point.size() == lower.size() && (point.array() >= lower.array()).all() &&
         (point.array() <= upper.array()).all();
}

Eigen::VectorXd Box::clamp(const Eigen::VectorXd& point) const {
  if (point.size() != lower.size()) throw std::invalid_argument("Box::clamp: dimension mismatch");
  return point.cwiseMax(lower).cwiseMin(upper);
}

Eigen::VectorXd Box::to_unit(const Eigen::VectorXd& point) const {
  if (point.size() != lower.size()) throw std::invalid_argument("Box::to_unit: dimension mismatch");
  return ((point - lower).array() / (upper - lower).array()).matrix();
}

Eigen::VectorXd Box::from_unit(const Eigen::VectorXd& unit_point) const {
  if (unit_point.size() != lower.size()) throw std::invalid_argument("Box::from_unit: dimension mismatch");
  return (lower.array() + unit_point.array() * (upper - lower).array()).matrix();
}

Eigen::VectorXd Box::sample(sim::RandomStream& rng) const {
  Eigen::VectorXd point(lower.size());
  for (Eigen::Index j = 0; j < lower.size(); ++j) point(j) = rng.uniform(lower(j), upper(j));
  return point;
}

}  // namespace mite::locomote
