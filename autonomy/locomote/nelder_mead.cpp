#include "autonomy/locomote/nelder_mead.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace mite::locomote {

sim::Problems NelderMeadParams::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "max_evaluations", max_evaluations, 1);
  sim::require_in(problems, "initial_step", initial_step, 1e-12, 1.0);
  sim::require_non_negative(problems, "tolerance", tolerance);
  return problems;
}

NelderMeadResult nelder_mead_minimise(const std::function<double(const Eigen::VectorXd&)>& objective,
                                      const Eigen::VectorXd& start, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper, const NelderMeadParams& params) {
  sim::throw_if_any(params.validate(), "nelder_mead_minimise");
  const Eigen::Index d = start.size();
  if (lower.size() != d || upper.size() != d || (lower.array() > upper.array()).any())
    throw std::invalid_argument("nelder_mead_minimise: bounds must match the start and have lower <= upper");

  NelderMeadResult result;
  auto clamp = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return x.cwiseMax(lower).cwiseMin(upper); };
  auto evaluate = [&](const Eigen::VectorXd& x) {
    ++result.evaluations;
    const double value = objective(x);
    return std::isfinite(value) ? value : std::numeric_limits<double>::infinity();
  };

  std::vector<Eigen::VectorXd> vertex(static_cast<std::size_t>(d + 1));
  std::vector<double> value(static_cast<std::size_t>(d + 1));
  vertex[0] = clamp(start);
  value[0] = evaluate(vertex[0]);
  for (Eigen::Index j = 0; j < d; ++j) {
    Eigen::VectorXd x = vertex[0];
    const double step = params.initial_step * (upper(j) - lower(j));
    // Step towards the roomier side so the vertex is not clamped back onto the start.
    x(j) += (upper(j) - x(j) >= x(j) - lower(j)) ? step : -step;
    vertex[static_cast<std::size_t>(j + 1)] = clamp(x);
    value[static_cast<std::size_t>(j + 1)] = evaluate(vertex[static_cast<std::size_t>(j + 1)]);
  }

  std::vector<std::size_t> order(static_cast<std::size_t>(d + 1));
  while (result.evaluations < params.max_evaluations) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return value[a] < value[b]; });
    const std::size_t best = order.front(), worst = order.back(), second_worst = order[order.size() - 2];
    if (std::abs(value[worst] - value[best]) <= params.tolerance) break;

    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(d);
    for (std::size_t i = 0; i + 1 < order.size(); ++i) centroid += vertex[order[i]];
    centroid /= static_cast<double>(d);

    const Eigen::VectorXd reflected = clamp(centroid + (centroid - vertex[worst]));
    const double reflected_value = evaluate(reflected);
    if (reflected_value < value[best]) {
      const Eigen::VectorXd expanded = clamp(centroid + 2.0 * (centroid - vertex[worst]));
      const double expanded_value = evaluate(expanded);
      if (expanded_value < reflected_value) {
        vertex[worst] = expanded;
        value[worst] = expanded_value;
      } else {
        vertex[worst] = reflected;
        value[worst] = reflected_value;
      }
      continue;
    }
    if (reflected_value < value[second_worst]) {
      vertex[worst] = reflected;
      value[worst] = reflected_value;
      continue;
    }
    const bool outside = reflected_value < value[worst];
    const Eigen::VectorXd contracted =
        outside ? clamp(centroid + 0.5 * (reflected - centroid)) : clamp(centroid + 0.5 * (vertex[worst] - centroid));
    const double contracted_value = evaluate(contracted);
    if (contracted_value < (outside ? reflected_value : value[worst])) {
      vertex[worst] = contracted;
      value[worst] = contracted_value;
      continue;
    }
    for (std::size_t i = 1; i < order.size(); ++i) {
      const std::size_t v = order[i];
      vertex[v] = clamp(vertex[best] + 0.5 * (vertex[v] - vertex[best]));
      value[v] = evaluate(vertex[v]);
    }
  }

  std::size_t best = 0;
  for (std::size_t i = 1; i < value.size(); ++i)
    if (value[i] < value[best]) best = i;
  result.argmin = vertex[best];
  result.minimum = value[best];
  return result;
}

}  // namespace mite::locomote
