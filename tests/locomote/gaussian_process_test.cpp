#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "autonomy/locomote/gaussian_process.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

double truth(double x) { return std::sin(3.0 * x) + 0.5 * x; }

struct Samples {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};

Samples noisy_samples(int count, double noise_sigma, std::uint64_t seed) {
  sim::RandomStream rng(seed, "test/gp/data");
  Samples s{Eigen::MatrixXd(count, 1), Eigen::VectorXd(count)};
  for (int i = 0; i < count; ++i) {
    s.x(i, 0) = rng.uniform(0.0, 4.0);
    s.y(i) = truth(s.x(i, 0)) + rng.normal(0.0, noise_sigma);
  }
  return s;
}

class GpCalibration : public ::testing::TestWithParam<KernelKind> {};

TEST_P(GpCalibration, PosteriorInterpolatesWithCalibratedVariance) {
  const Samples data = noisy_samples(25, 0.05, 3);
  GpFitParams params;
  params.kernel = GetParam();
  sim::RandomStream rng(1, "test/gp/fit");
  const GpFitResult fit = fit_gaussian_process(data.x, data.y, params, rng);

  // Held-out noise-free truths on a grid inside the data range.
  const int held_out = 200;
  Eigen::MatrixXd grid(held_out, 1);
  for (int i = 0; i < held_out; ++i) grid(i, 0) = 0.1 + 3.8 * (i + 0.5) / held_out;
  const GpPrediction p = fit.model.predict(grid);
  int inside = 0;
  double squared_error = 0.0;
  for (int i = 0; i < held_out; ++i) {
    const double error = p.mean(i) - truth(grid(i, 0));
    squared_error += error * error;
    if (std::abs(error) <= 2.0 * std::sqrt(p.variance(i))) ++inside;
  }
  const double coverage = static_cast<double>(inside) / held_out;
  EXPECT_GE(coverage, 0.85) << "2-sigma coverage of held-out truths";
  EXPECT_LT(std::sqrt(squared_error / held_out), 0.08);
  // The fitted noise should be close to the true observation noise (sigma 0.05).
  EXPECT_GT(std::sqrt(fit.model.observation_noise_variance()), 0.01);
  EXPECT_LT(std::sqrt(fit.model.observation_noise_variance()), 0.15);

  // Small variance at the data, much larger far away from it.
  const GpPrediction at_data = fit.model.predict(data.x);
  Eigen::MatrixXd far(1, 1);
  far << 9.0;
  const GpPrediction away = fit.model.predict(far);
  EXPECT_LT(at_data.variance.maxCoeff(), 0.01);
  EXPECT_GT(away.variance(0), 100.0 * at_data.variance.maxCoeff());
  EXPECT_GT(fit.ops.multiply_accumulates, 0u);
  EXPECT_GT(fit.likelihood_evaluations, 0);
}

INSTANTIATE_TEST_SUITE_P(Kernels, GpCalibration, ::testing::Values(KernelKind::rbf, KernelKind::matern52));

TEST(GaussianProcess, NoiselessFitPassesThroughTheData) {
  Eigen::MatrixXd x(5, 1);
  x << 0.0, 1.0, 2.0, 3.0, 4.0;
  Eigen::VectorXd y = x.col(0).unaryExpr([](double v) { return truth(v); });
  KernelHyperparameters h;
  h.length_scales = Eigen::VectorXd::Constant(1, 1.0);
  h.noise_variance = 1e-10;
  const GaussianProcess gp(KernelKind::rbf, h, x, y);
  const GpPrediction p = gp.predict(x);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(p.mean(i), y(i), 1e-4);
    EXPECT_LT(p.variance(i), 1e-6);
  }
}

TEST(GaussianProcess, FittingRaisesTheMarginalLikelihood) {
  const Samples data = noisy_samples(20, 0.1, 4);
  KernelHyperparameters poor;
  poor.length_scales = Eigen::VectorXd::Constant(1, 20.0);
  poor.noise_variance = 0.5;
  const GaussianProcess unfitted(KernelKind::matern52, poor, data.x, data.y);
  sim::RandomStream rng(2, "test/gp/fit");
  const GpFitResult fit = fit_gaussian_process(data.x, data.y, GpFitParams{}, rng, poor);
  EXPECT_GT(fit.model.log_marginal_likelihood(), unfitted.log_marginal_likelihood() + 1.0);
}

TEST(GaussianProcess, KernelsMatchTheirFormulas) {
  KernelHyperparameters h;
  h.length_scales = Eigen::Vector2d(1.0, 2.0);
  h.signal_variance = 1.5;
  const Eigen::Vector2d a(0.0, 0.0), b(1.0, 2.0);  // scaled distance r = sqrt(2)
  EXPECT_DOUBLE_EQ(kernel_value(KernelKind::rbf, h, a, b), 1.5 * std::exp(-1.0));
  const double r = std::sqrt(5.0 * 2.0);
  EXPECT_NEAR(kernel_value(KernelKind::matern52, h, a, b), 1.5 * (1.0 + r + r * r / 3.0) * std::exp(-r), 1e-15);
  EXPECT_DOUBLE_EQ(kernel_value(KernelKind::matern52, h, a, a), 1.5);
}

TEST(GaussianProcess, ValidateNamesTheField) {
  KernelHyperparameters h;
  h.length_scales = Eigen::Vector2d(1.0, -1.0);
  const sim::Problems problems = h.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "length_scales/1: expected a finite number > 0, got -1");
  GpFitParams params;
  params.search.max_evaluations = 0;
  params.max_noise_variance = 1e-9;
  const sim::Problems fit_problems = params.validate();
  ASSERT_EQ(fit_problems.size(), 2u);
  EXPECT_EQ(fit_problems[0], "search/max_evaluations: expected an integer >= 1, got 0");
  EXPECT_EQ(fit_problems[1].rfind("max_noise_variance: expected a number in [", 0), 0u);
}

TEST(GaussianProcess, FitRepeatsBitForBit) {
  const Samples data = noisy_samples(15, 0.1, 5);
  auto run = [&] {
    sim::RandomStream rng(8, "test/gp/fit");
    return fit_gaussian_process(data.x, data.y, GpFitParams{}, rng);
  };
  const GpFitResult a = run(), b = run();
  Eigen::MatrixXd grid = Eigen::VectorXd::LinSpaced(50, -1.0, 5.0);
  const GpPrediction pa = a.model.predict(grid), pb = b.model.predict(grid);
  EXPECT_EQ(std::memcmp(pa.mean.data(), pb.mean.data(), sizeof(double) * 50), 0);
  EXPECT_EQ(std::memcmp(pa.variance.data(), pb.variance.data(), sizeof(double) * 50), 0);
  EXPECT_EQ(a.ops, b.ops);
}

}  // namespace
}  // namespace mite::locomote
