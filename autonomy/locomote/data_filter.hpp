#pragma once
// The data filter f(D) of the paper's Algorithm "On-Device Model-based RL": k-means on
// standardised (state, action) rows keeps the point nearest each centroid, so a dataset piled up
// near the initial state becomes a subset of chosen size with roughly uniform coverage.
// A random subset of the same size is the baseline it is compared with.
#include <Eigen/Dense>
#include <vector>

#include "autonomy/locomote/kmeans.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

struct DataFilterParams {
  int subset_size = 500;     // rows kept = clusters of k-means
  int max_iterations = 100;  // Lloyd iterations at most
  bool standardise = true;   // z-score columns before clustering

  sim::Problems validate() const;
  // validate() plus: subset_size no larger than the rows available.
  sim::Problems validate_for(Eigen::Index row_count) const;
};

struct DataFilterResult {
  std::vector<Eigen::Index> kept_rows;  // ascending row indices into the input, subset_size of them
  KMeansResult clustering;
  OpCounts ops;                         // k-means plus standardisation and representative search
};

// One row per sample: the caller concatenates state and action columns.
// Throws std::invalid_argument if params.validate_for(rows.rows()) reports problems.
DataFilterResult representative_subset(const Eigen::MatrixXd& rows, const DataFilterParams& params,
                                       sim::RandomStream& rng);

// `subset_size` distinct row indices in [0, row_count), uniformly at random, ascending.
// Throws std::invalid_argument if subset_size is negative or exceeds row_count.
std::vector<Eigen::Index> random_subset(Eigen::Index row_count, int subset_size, sim::RandomStream& rng);

// The rows of `rows` at `indices`, in that order.
Eigen::MatrixXd select_rows(const Eigen::MatrixXd& rows, const std::vector<Eigen::Index>& indices);

}  // namespace mite::locomote
