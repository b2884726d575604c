#include "autonomy/locomote/kmeans.hpp"

#include <algorithm>
#include <limits>

namespace mite::locomote {
namespace {

// Points and centroids are copied into row-major buffers so each point is contiguous and every
// distance is summed feature by feature in the same order.
struct RowMajor {
  std::vector<double> values;
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;

  const double* row(Eigen::Index i) const { return values.data() + i * cols; }
  double* row(Eigen::Index i) { return values.data() + i * cols; }
};

RowMajor to_row_major(const Eigen::MatrixXd& m) {
  RowMajor out{std::vector<double>(static_cast<std::size_t>(m.rows() * m.cols())), m.rows(), m.cols()};
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out.row(i)[j] = m(i, j);
  return out;
}

double squared_distance(const double* a, const double* b, Eigen::Index dims) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < dims; ++j) {
    const double diff = a[j] - b[j];
    sum += diff * diff;
  }
  return sum;
}

// k-means++: each next centre is drawn with probability proportional to its squared distance
// from the nearest centre chosen so far.
RowMajor seed_centroids(const RowMajor& points, int clusters, sim::RandomStream& rng, OpCounts& ops) {
  const Eigen::Index n = points.rows;
  const Eigen::Index d = points.cols;
  RowMajor centroids{std::vector<double>(static_cast<std::size_t>(clusters * d)), clusters, d};
  std::vector<char> chosen(static_cast<std::size_t>(n), 0);
  std::vector<double> nearest(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  auto take = [&](Eigen::Index point, int centre) {
    chosen[static_cast<std::size_t>(point)] = 1;
    std::copy(points.row(point), points.row(point) + d, centroids.row(centre));
    for (Eigen::Index i = 0; i < n; ++i) {
      const double dist = squared_distance(points.row(i), points.row(point), d);
      if (dist < nearest[static_cast<std::size_t>(i)]) nearest[static_cast<std::size_t>(i)] = dist;
    }
    ops.multiply_accumulates += static_cast<std::uint64_t>(n * d);
    ops.comparisons += static_cast<std::uint64_t>(n);
  };
  take(static_cast<Eigen::Index>(rng.uniform_index(static_cast<std::uint64_t>(n))), 0);
  for (int c = 1; c < clusters; ++c) {
    double total = 0.0;
    for (double w : nearest) total += w;
    Eigen::Index next = 0;
    if (total > 0.0) {
      next = static_cast<Eigen::Index>(rng.discrete(nearest));
    } else {
      // Every point coincides with a centre already: take the first point not yet used.
      while (chosen[static_cast<std::size_t>(next)]) ++next;
    }
    take(next, c);
  }
  return centroids;
}

}  // namespace

sim::Problems KMeansParams::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "clusters", clusters, 1);
  sim::require_at_least(problems, "max_iterations", max_iterations, 1);
  return problems;
}

sim::Problems KMeansParams::validate_for(Eigen::Index point_count) const {
  sim::Problems problems = validate();
  sim::require_at_most_available(problems, "clusters", clusters, point_count, "points");
  return problems;
}

KMeansResult kmeans(const Eigen::MatrixXd& points, const KMeansParams& params, sim::RandomStream& rng) {
  sim::throw_if_any(params.validate_for(points.rows()), "kmeans");
  const RowMajor data = to_row_major(points);
  const Eigen::Index n = data.rows;
  const Eigen::Index d = data.cols;
  const int k = params.clusters;

  KMeansResult result;
  RowMajor centroids = seed_centroids(data, k, rng, result.ops);
  std::vector<int> assignment(static_cast<std::size_t>(n), -1);
  std::vector<double> distance(static_cast<std::size_t>(n), 0.0);
  std::vector<int> sizes(static_cast<std::size_t>(k), 0);

  for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
    Eigen::Index changes = 0;
    std::fill(sizes.begin(), sizes.end(), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      int best = 0;
      double best_distance = squared_distance(data.row(i), centroids.row(0), d);
      for (int c = 1; c < k; ++c) {
        const double dist = squared_distance(data.row(i), centroids.row(c), d);
        if (dist < best_distance) {  // strict: ties go to the lower cluster index
          best_distance = dist;
          best = c;
        }
      }
      const auto idx = static_cast<std::size_t>(i);
      if (assignment[idx] != best) ++changes;
      assignment[idx] = best;
      distance[idx] = best_distance;
      ++sizes[static_cast<std::size_t>(best)];
    }
    result.ops.multiply_accumulates += static_cast<std::uint64_t>(n * k * d);
    result.ops.comparisons += static_cast<std::uint64_t>(n * (k - 1));

    // An empty cluster takes the point farthest from its centroid among clusters with more than
    // one member; n >= k guarantees such a point exists, so every cluster ends non-empty.
    for (int c = 0; c < k; ++c) {
      if (sizes[static_cast<std::size_t>(c)] > 0) continue;
      Eigen::Index farthest = -1;
      for (Eigen::Index i = 0; i < n; ++i) {
        const auto idx = static_cast<std::size_t>(i);
        if (sizes[static_cast<std::size_t>(assignment[idx])] < 2) continue;
        if (farthest < 0 || distance[idx] > distance[static_cast<std::size_t>(farthest)]) farthest = i;
      }
      result.ops.comparisons += static_cast<std::uint64_t>(n);
      const auto moved = static_cast<std::size_t>(farthest);
      --sizes[static_cast<std::size_t>(assignment[moved])];
      assignment[moved] = c;
      distance[moved] = 0.0;
      sizes[static_cast<std::size_t>(c)] = 1;
      std::copy(data.row(farthest), data.row(farthest) + d, centroids.row(c));
      ++changes;
    }

    result.iterations = iteration + 1;
    if (changes == 0) {
      // Centroids are already the means of this assignment.
      result.converged = true;
      break;
    }

    std::fill(centroids.values.begin(), centroids.values.end(), 0.0);
    for (Eigen::Index i = 0; i < n; ++i) {
      double* sum = centroids.row(assignment[static_cast<std::size_t>(i)]);
      const double* point = data.row(i);
      for (Eigen::Index j = 0; j < d; ++j) sum[j] += point[j];
    }
    for (int c = 0; c < k; ++c) {
      const double count = static_cast<double>(sizes[static_cast<std::size_t>(c)]);
      double* centroid = centroids.row(c);
      for (Eigen::Index j = 0; j < d; ++j) centroid[j] /= count;
    }
    result.ops.elementwise += static_cast<std::uint64_t>(n * d + k * d);
  }

  // Distances to the final centroids (the last update may have moved them).
  result.inertia = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    distance[idx] = squared_distance(data.row(i), centroids.row(assignment[idx]), d);
    result.inertia += distance[idx];
  }
  result.ops.multiply_accumulates += static_cast<std::uint64_t>(n * d);

  result.centroids.resize(k, d);
  for (int c = 0; c < k; ++c)
    for (Eigen::Index j = 0; j < d; ++j) result.centroids(c, j) = centroids.row(c)[j];
  result.assignment = std::move(assignment);
  result.cluster_sizes = std::move(sizes);
  result.squared_distances = std::move(distance);
  return result;
}

}  // namespace mite::locomote
