#include <gtest/gtest.h>

#include <cmath>

#include "autonomy/locomote/filter_study.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

Eigen::Vector2d pendulum(const Eigen::Vector2d& s, double u) {
  return Eigen::Vector2d(s(0) + 0.1 * s(1), s(1) + 0.1 * (-4.0 * std::sin(s(0)) + u));
}

// Like repeated trials: 95 % of transitions within 0.1 of the initial state, 5 % over [-2, 2]^2.
Transitions skewed(int count, double broad_spread, int broad_every, sim::RandomStream& rng) {
  Transitions t{Eigen::MatrixXd(count, 2), Eigen::MatrixXd(count, 1), Eigen::MatrixXd(count, 2)};
  for (int i = 0; i < count; ++i) {
    const double spread = i % broad_every == 0 ? broad_spread : 0.1;
    const Eigen::Vector2d s(rng.uniform(-spread, spread), rng.uniform(-spread, spread));
    const double u = rng.uniform(-1.0, 1.0);
    t.states.row(i) = s.transpose();
    t.actions(i, 0) = u;
    t.next_states.row(i) = pendulum(s, u).transpose();
  }
  return t;
}

MlpDynamicsParams single_small_mlp() {
  MlpDynamicsParams p;
  p.hidden_units = {32, 32};
  p.ensemble_size = 1;
  p.epochs = 40;
  p.learning_rate = 3e-3;
  p.bootstrap = false;
  return p;
}

FilterStudyParams small_study() {
  FilterStudyParams p;
  p.subset_sizes = {200, 100};
  p.models_per_size = 3;
  p.kmeans_iterations = 50;
  return p;
}

TEST(FilterStudy, FilteredSubsetsBeatRandomOnesOnSkewedData) {
  sim::RandomStream data_rng(1, "test/study/data");
  const Transitions data = skewed(1000, 2.0, 20, data_rng);
  const Transitions validation = skewed(300, 2.0, 1, data_rng);  // all broad
  sim::RandomStream rng(2, "test/study");
  const std::vector<FilterStudyPoint> points =
      run_filter_study(data, validation, small_study(), mlp_model_trainer(single_small_mlp()), rng);
  ASSERT_EQ(points.size(), 5u);
  EXPECT_EQ(points[0].kind, SubsetKind::full);
  EXPECT_EQ(points[0].size, 1000);
  for (std::size_t i = 1; i < points.size(); i += 2) {
    const FilterStudyPoint& filtered = points[i];
    const FilterStudyPoint& random = points[i + 1];
    EXPECT_EQ(filtered.kind, SubsetKind::filtered);
    EXPECT_EQ(random.kind, SubsetKind::random);
    EXPECT_EQ(filtered.size, random.size);
    EXPECT_EQ(filtered.validation_errors.size(), 3u);
    EXPECT_GT(filtered.filter_ops.multiply_accumulates, 0u);
    EXPECT_EQ(random.filter_ops.multiply_accumulates, 0u);
    EXPECT_GT(filtered.training_ops.multiply_accumulates, 0u);
    // The paper's effect, strongly: representative subsets cover the validation region.
    EXPECT_LT(filtered.mean_error, 0.5 * random.mean_error) << "size " << filtered.size;
  }
  // Filtering 1000 -> 200 also beats training on all of the (mostly redundant) data.
  EXPECT_LT(points[1].mean_error, points[0].mean_error);
}

TEST(FilterStudy, RepeatsBitForBitAndRefusesBadSizes) {
  sim::RandomStream data_rng(3, "test/study/data");
  const Transitions data = skewed(300, 2.0, 10, data_rng);
  const Transitions validation = skewed(100, 2.0, 1, data_rng);
  FilterStudyParams params = small_study();
  params.subset_sizes = {50};
  params.models_per_size = 2;
  MlpDynamicsParams net = single_small_mlp();
  net.epochs = 5;
  auto run = [&] {
    sim::RandomStream rng(4, "test/study");
    return run_filter_study(data, validation, params, mlp_model_trainer(net), rng);
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].validation_errors, b[i].validation_errors);
    EXPECT_EQ(a[i].training_ops, b[i].training_ops);
  }

  FilterStudyParams bad = small_study();
  bad.subset_sizes = {400, 0};
  bad.models_per_size = 0;
  const sim::Problems problems = bad.validate_for(300);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0], "subset_sizes/1: expected an integer >= 1, got 0");
  EXPECT_EQ(problems[1], "models_per_size: expected an integer >= 1, got 0");
  EXPECT_EQ(problems[2], "subset_sizes/0: expected at most the 300 transitions available, got 400");
  sim::RandomStream rng(1, "x");
  EXPECT_THROW(run_filter_study(data, validation, bad, mlp_model_trainer(net), rng), std::invalid_argument);
}

}  // namespace
}  // namespace mite::locomote
