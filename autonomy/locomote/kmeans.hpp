#pragma once
// K-means clustering (k-means++ seeding, Lloyd iterations) with a fixed summation order, so the
// same points and random stream always give the same clusters, bit for bit.
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "autonomy/locomote/op_counts.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::locomote {

struct KMeansParams {
  int clusters = 8;
  int max_iterations = 100;

  sim::Problems validate() const;
  // validate() plus the checks that need the data: at least `clusters` points.
  sim::Problems validate_for(Eigen::Index point_count) const;
};

struct KMeansResult {
  Eigen::MatrixXd centroids;         // clusters x features
  std::vector<int> assignment;       // cluster of each point
  std::vector<int> cluster_sizes;    // every cluster holds at least one point
  std::vector<double> squared_distances;  // of each point to its cluster's final centroid
  double inertia = 0.0;              // sum of squared distances to the assigned centroid
  int iterations = 0;                // Lloyd iterations run
  bool converged = false;            // assignments stopped changing before max_iterations
  OpCounts ops;
};

// Clusters the rows of `points` (one point per row). Draws only k-means++ seeding from `rng`.
// Throws std::invalid_argument if params.validate_for(points.rows()) reports problems.
KMeansResult kmeans(const Eigen::MatrixXd& points, const KMeansParams& params, sim::RandomStream& rng);

}  // namespace mite::locomote
