#include "autonomy/locomote/data_filter.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "autonomy/locomote/standardise.hpp"

namespace mite::locomote {

sim::Problems DataFilterParams::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "subset_size", subset_size, 1);
  sim::require_at_least(problems, "max_iterations", max_iterations, 1);
  return problems;
}

sim::Problems DataFilterParams::validate_for(Eigen::Index row_count) const {
  sim::Problems problems = validate();
  sim::require_at_most_available(problems, "subset_size", subset_size, row_count, "rows");
  return problems;
}

DataFilterResult representative_subset(const Eigen::MatrixXd& rows, const DataFilterParams& params,
                                       sim::RandomStream& rng) {
  sim::throw_if_any(params.validate_for(rows.rows()), "representative_subset");
  DataFilterResult result;
  const Eigen::Index n = rows.rows();
  const Eigen::Index d = rows.cols();
  Eigen::MatrixXd clustered;
  if (params.standardise) {
    clustered = fit_standardiser(rows).apply(rows);
    // Mean and variance pass, then one subtract-and-divide per value.
    result.ops.multiply_accumulates += static_cast<std::uint64_t>(n * d);
    result.ops.elementwise += static_cast<std::uint64_t>(2 * n * d);
  } else {
    clustered = rows;
  }

  const KMeansParams kmeans_params{params.subset_size, params.max_iterations};
  result.clustering = kmeans(clustered, kmeans_params, rng);
  result.ops += result.clustering.ops;

  // Each cluster's representative is its member nearest the centroid (lowest row on ties).
  const int k = params.subset_size;
  std::vector<Eigen::Index> nearest(static_cast<std::size_t>(k), -1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    const auto cluster = static_cast<std::size_t>(result.clustering.assignment[idx]);
    const Eigen::Index current = nearest[cluster];
    if (current < 0 ||
        result.clustering.squared_distances[idx] < result.clustering.squared_distances[static_cast<std::size_t>(current)]) {
      nearest[cluster] = i;
    }
  }
  result.ops.comparisons += static_cast<std::uint64_t>(n);
  std::sort(nearest.begin(), nearest.end());
  result.kept_rows = std::move(nearest);
  return result;
}

std::vector<Eigen::Index> random_subset(Eigen::Index row_count, int subset_size, sim::RandomStream& rng) {
  if (subset_size < 0 || subset_size > row_count) {
    throw std::invalid_argument("random_subset: subset_size: expected an integer in [0, " +
                                std::to_string(row_count) + "], got " + std::to_string(subset_size));
  }
  // Partial Fisher-Yates: the first subset_size slots become a uniform sample without replacement.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(row_count));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  for (int i = 0; i < subset_size; ++i) {
    const auto remaining = static_cast<std::uint64_t>(row_count - i);
    const auto j = static_cast<std::size_t>(i) + static_cast<std::size_t>(rng.uniform_index(remaining));
    std::swap(order[static_cast<std::size_t>(i)], order[j]);
  }
  order.resize(static_cast<std::size_t>(subset_size));
  std::sort(order.begin(), order.end());
  return order;
}

Eigen::MatrixXd select_rows(const Eigen::MatrixXd& rows, const std::vector<Eigen::Index>& indices) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(indices.size()), rows.cols());
  for (std::size_t r = 0; r < indices.size(); ++r) {
    if (indices[r] < 0 || indices[r] >= rows.rows()) throw std::out_of_range("select_rows: index out of range");
    out.row(static_cast<Eigen::Index>(r)) = rows.row(indices[r]);
  }
  return out;
}

}  // namespace mite::locomote
