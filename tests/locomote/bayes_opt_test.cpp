#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "autonomy/locomote/bayes_opt.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

// Branin-Hoo on [-5, 10] x [0, 15]: three global minima of 0.397887.
double branin(const Eigen::VectorXd& x) {
  const double pi = std::numbers::pi;
  const double b = 5.1 / (4.0 * pi * pi), c = 5.0 / pi, t = 1.0 / (8.0 * pi);
  const double term = x(1) - b * x(0) * x(0) + c * x(0) - 6.0;
  return term * term + 10.0 * (1.0 - t) * std::cos(x(0)) + 10.0;
}
constexpr double kBraninMinimum = 0.397887;

Box branin_box() { return Box{Eigen::Vector2d(-5.0, 0.0), Eigen::Vector2d(10.0, 15.0)}; }

TEST(ExpectedImprovement, MatchesClosedFormCases) {
  EXPECT_DOUBLE_EQ(expected_improvement(1.0, 0.0, 3.0, 0.0), 2.0);      // certain improvement
  EXPECT_DOUBLE_EQ(expected_improvement(4.0, 0.0, 3.0, 0.0), 0.0);      // certain non-improvement
  EXPECT_NEAR(expected_improvement(0.0, 1.0, 0.0, 0.0), 1.0 / std::sqrt(2.0 * std::numbers::pi), 1e-15);
  EXPECT_GT(expected_improvement(0.0, 2.0, 0.0, 0.0), expected_improvement(0.0, 1.0, 0.0, 0.0));
}

// Budget of 30 evaluations (5 random, 25 guided): BO must land within 0.1 of Branin's minimum on
// every seed and beat random search with the same budget on average.
TEST(BayesOpt, FindsTheBraninMinimumAndBeatsRandomSearch) {
  const int budget = 30;
  const int seeds = 4;
  double bo_total = 0.0, random_total = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const OptimisationResult bo =
        minimise(branin, branin_box(), budget, BayesOptParams{}, sim::RandomStream(seed, "test/bo"));
    sim::RandomStream random_rng(seed, "test/random-search");
    const OptimisationResult random = random_search(branin, branin_box(), budget, Goal::minimise, random_rng);
    EXPECT_EQ(bo.scores.size(), static_cast<std::size_t>(budget));
    EXPECT_LT(bo.best_score, kBraninMinimum + 0.1) << "seed " << seed;
    EXPECT_TRUE(branin_box().contains(bo.best_point));
    bo_total += bo.best_score;
    random_total += random.best_score;
  }
  EXPECT_LT(bo_total / seeds, random_total / seeds);
  EXPECT_LT(bo_total / seeds - kBraninMinimum, 0.5 * (random_total / seeds - kBraninMinimum));
}

TEST(BayesOpt, MaximisesAGaussianBump) {
  const Eigen::Vector2d peak(0.3, -0.6);
  auto bump = [&](const Eigen::VectorXd& x) { return 2.0 * std::exp(-4.0 * (x - peak).squaredNorm()); };
  const Box box{Eigen::Vector2d(-2.0, -2.0), Eigen::Vector2d(2.0, 2.0)};
  const OptimisationResult r = maximise(bump, box, 25, BayesOptParams{}, sim::RandomStream(3, "test/bo"));
  EXPECT_GT(r.best_score, 1.98);
  EXPECT_LT((r.best_point - peak).norm(), 0.1);
  EXPECT_GT(r.ops.multiply_accumulates, 0u);
}

TEST(BayesOpt, ProposeObserveRepeatsBitForBit) {
  auto run = [] {
    BayesianOptimiser optimiser(branin_box(), BayesOptParams{}, sim::RandomStream(11, "test/bo"));
    std::vector<double> trace;
    for (int i = 0; i < 12; ++i) {
      const Eigen::VectorXd x = optimiser.propose();
      EXPECT_TRUE(branin_box().contains(x));
      optimiser.observe(x, branin(x));
      trace.push_back(x(0));
      trace.push_back(x(1));
    }
    return std::make_pair(trace, optimiser.ops());
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.first.size(), b.first.size());
  EXPECT_EQ(std::memcmp(a.first.data(), b.first.data(), sizeof(double) * a.first.size()), 0);
  EXPECT_EQ(a.second, b.second);
}

TEST(BayesOpt, RefusesBadInput) {
  const Box inverted{Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(1.0, 1.0)};
  const sim::Problems problems = inverted.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "upper/1: expected a number > lower/1 (1), got 1");
  BayesOptParams params;
  params.initial_points = 0;
  EXPECT_EQ(params.validate().at(0), "initial_points: expected an integer >= 1, got 0");
  EXPECT_THROW(BayesianOptimiser(inverted, BayesOptParams{}, sim::RandomStream(1, "x")), std::invalid_argument);
  BayesianOptimiser optimiser(branin_box(), BayesOptParams{}, sim::RandomStream(1, "x"));
  EXPECT_THROW(optimiser.observe(Eigen::Vector2d(20.0, 0.0), 1.0), std::invalid_argument);
  EXPECT_THROW(optimiser.observe(Eigen::Vector2d(0.0, 0.0), NAN), std::invalid_argument);
  EXPECT_THROW(minimise(branin, branin_box(), 0, BayesOptParams{}, sim::RandomStream(1, "x")), std::invalid_argument);
}

}  // namespace
}  // namespace mite::locomote
