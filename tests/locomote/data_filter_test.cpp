#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>

#include "autonomy/locomote/data_filter.hpp"
#include "autonomy/locomote/kmeans.hpp"
#include "autonomy/locomote/standardise.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

// `per_cluster` points around each of `centres` (one centre per row), Gaussian with `sigma`.
Eigen::MatrixXd blobs(const Eigen::MatrixXd& centres, int per_cluster, double sigma, std::uint64_t seed) {
  sim::RandomStream rng(seed, "test/blobs");
  Eigen::MatrixXd points(centres.rows() * per_cluster, centres.cols());
  for (Eigen::Index c = 0; c < centres.rows(); ++c)
    for (int p = 0; p < per_cluster; ++p)
      for (Eigen::Index j = 0; j < centres.cols(); ++j)
        points(c * per_cluster + p, j) = centres(c, j) + rng.normal(0.0, sigma);
  return points;
}

Eigen::MatrixXd four_corners() {
  Eigen::MatrixXd centres(4, 2);
  centres << 0, 0, 10, 0, 0, 10, 10, 10;
  return centres;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(KMeans, RecoversWellSeparatedClusters) {
  const Eigen::MatrixXd centres = four_corners();
  const Eigen::MatrixXd points = blobs(centres, 50, 0.5, 1);
  sim::RandomStream rng(7, "test/kmeans");
  const KMeansResult result = kmeans(points, KMeansParams{4, 100}, rng);
  ASSERT_TRUE(result.converged);
  // Every true blob maps to exactly one cluster, and the four clusters are distinct.
  std::set<int> labels;
  for (int c = 0; c < 4; ++c) {
    const int label = result.assignment[static_cast<std::size_t>(c * 50)];
    for (int p = 0; p < 50; ++p) EXPECT_EQ(result.assignment[static_cast<std::size_t>(c * 50 + p)], label);
    labels.insert(label);
    EXPECT_LT((result.centroids.row(label) - centres.row(c)).norm(), 0.3);
    EXPECT_EQ(result.cluster_sizes[static_cast<std::size_t>(label)], 50);
  }
  EXPECT_EQ(labels.size(), 4u);
  // Seeding costs one distance per point per centre; each iteration one per point per cluster.
  const std::uint64_t n = 200, d = 2, k = 4;
  EXPECT_EQ(result.ops.multiply_accumulates,
            k * n * d + static_cast<std::uint64_t>(result.iterations) * n * k * d + n * d);
}

TEST(KMeans, EveryClusterNonEmptyEvenWithDuplicatePoints) {
  Eigen::MatrixXd points = Eigen::MatrixXd::Zero(10, 3);
  points.row(9).setConstant(1.0);  // two distinct values, five clusters
  sim::RandomStream rng(3, "test/kmeans");
  const KMeansResult result = kmeans(points, KMeansParams{5, 50}, rng);
  for (int size : result.cluster_sizes) EXPECT_GE(size, 1);
  EXPECT_DOUBLE_EQ(result.inertia, 0.0);
}

TEST(KMeans, ValidateNamesTheField) {
  const sim::Problems zero = (KMeansParams{0, 10}.validate());
  ASSERT_EQ(zero.size(), 1u);
  EXPECT_EQ(zero[0], "clusters: expected an integer >= 1, got 0");
  const sim::Problems too_many = KMeansParams{20, 10}.validate_for(10);
  ASSERT_EQ(too_many.size(), 1u);
  EXPECT_EQ(too_many[0], "clusters: expected at most the 10 points available, got 20");
  EXPECT_EQ((KMeansParams{3, 0}.validate()[0]), "max_iterations: expected an integer >= 1, got 0");
  sim::RandomStream rng(1, "test/kmeans");
  EXPECT_THROW(kmeans(Eigen::MatrixXd::Zero(5, 2), KMeansParams{6, 10}, rng), std::invalid_argument);
}

TEST(Standardiser, ZeroMeanUnitVarianceAndConstantColumnsStayFinite) {
  Eigen::MatrixXd rows(4, 2);
  rows << 1, 5, 2, 5, 3, 5, 4, 5;
  const Standardiser s = fit_standardiser(rows);
  const Eigen::MatrixXd z = s.apply(rows);
  EXPECT_NEAR(z.col(0).mean(), 0.0, 1e-15);
  EXPECT_NEAR(z.col(0).squaredNorm() / 4.0, 1.0, 1e-12);
  EXPECT_TRUE(z.col(1).isZero());
  EXPECT_TRUE(s.restore(z).isApprox(rows, 1e-14));
}

// Data piled up near one state (like repeated hover trials) plus a sparse broad cloud.
Eigen::MatrixXd skewed_dataset(std::uint64_t seed) {
  sim::RandomStream rng(seed, "test/skewed");
  Eigen::MatrixXd rows(4000, 12);
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    const bool near_hover = i % 10 != 0;
    for (Eigen::Index j = 0; j < rows.cols(); ++j) rows(i, j) = rng.normal(0.0, near_hover ? 0.05 : 1.0);
  }
  return rows;
}

TEST(DataFilter, RepresentativeSubsetHasRequestedSizeAndFlattensDensity) {
  const Eigen::MatrixXd rows = skewed_dataset(11);
  sim::RandomStream rng(5, "test/filter");
  const DataFilterResult filtered = representative_subset(rows, DataFilterParams{200, 30, true}, rng);
  ASSERT_EQ(filtered.kept_rows.size(), 200u);
  EXPECT_TRUE(std::is_sorted(filtered.kept_rows.begin(), filtered.kept_rows.end()));
  EXPECT_EQ(std::set<Eigen::Index>(filtered.kept_rows.begin(), filtered.kept_rows.end()).size(), 200u);
  // The broad cloud is 10 % of the data; k-means representatives over-sample it, random does not.
  auto broad_fraction = [](const std::vector<Eigen::Index>& kept) {
    const auto broad = std::count_if(kept.begin(), kept.end(), [](Eigen::Index i) { return i % 10 == 0; });
    return static_cast<double>(broad) / static_cast<double>(kept.size());
  };
  sim::RandomStream baseline_rng(5, "test/random-subset");
  const std::vector<Eigen::Index> random = random_subset(rows.rows(), 200, baseline_rng);
  EXPECT_GT(broad_fraction(filtered.kept_rows), 0.5);
  EXPECT_LT(broad_fraction(random), 0.2);
  EXPECT_EQ(select_rows(rows, filtered.kept_rows).rows(), 200);
}

TEST(DataFilter, RefusesSizesLargerThanTheDataAndZero) {
  const sim::Problems too_large = DataFilterParams{600, 10, true}.validate_for(500);
  ASSERT_EQ(too_large.size(), 1u);
  EXPECT_EQ(too_large[0], "subset_size: expected at most the 500 rows available, got 600");
  EXPECT_EQ((DataFilterParams{0, 10, true}.validate()[0]), "subset_size: expected an integer >= 1, got 0");
  EXPECT_TRUE((DataFilterParams{500, 10, true}.validate_for(500).empty()));
  sim::RandomStream rng(1, "test/filter");
  EXPECT_THROW(representative_subset(Eigen::MatrixXd::Zero(3, 2), DataFilterParams{4, 10, true}, rng),
               std::invalid_argument);
  EXPECT_THROW(random_subset(3, 4, rng), std::invalid_argument);
}

TEST(DataFilter, RepeatsBitForBitWithTheSameSeed) {
  const Eigen::MatrixXd rows = skewed_dataset(2);
  auto run = [&](std::uint64_t seed) {
    sim::RandomStream rng(seed, "test/filter");
    return representative_subset(rows, DataFilterParams{100, 20, true}, rng);
  };
  const DataFilterResult a = run(9), b = run(9), c = run(10);
  EXPECT_EQ(a.kept_rows, b.kept_rows);
  EXPECT_TRUE(same_bits(a.clustering.centroids, b.clustering.centroids));
  EXPECT_EQ(a.ops, b.ops);
  EXPECT_NE(a.kept_rows, c.kept_rows);
  sim::RandomStream r1(4, "test/random"), r2(4, "test/random");
  EXPECT_EQ(random_subset(1000, 50, r1), random_subset(1000, 50, r2));
}

}  // namespace
}  // namespace mite::locomote
