#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "autonomy/locomote/mlp_dynamics.hpp"
#include "sim/random.hpp"

namespace mite::locomote {
namespace {

// Known linear system: 3 states, 2 actions, s' = A s + B a.
Eigen::MatrixXd system_a() {
  Eigen::MatrixXd a(3, 3);
  a << 0.95, 0.10, 0.00,
      -0.10, 0.90, 0.05,
       0.00, 0.00, 0.98;
  return a;
}
Eigen::MatrixXd system_b() {
  Eigen::MatrixXd b(3, 2);
  b << 0.10, 0.00,
       0.00, 0.20,
       0.05, -0.05;
  return b;
}

Transitions linear_transitions(int count, double spread, sim::RandomStream& rng) {
  Transitions t{Eigen::MatrixXd(count, 3), Eigen::MatrixXd(count, 2), Eigen::MatrixXd(count, 3)};
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < 3; ++j) t.states(i, j) = rng.uniform(-spread, spread);
    for (int j = 0; j < 2; ++j) t.actions(i, j) = rng.uniform(-1.0, 1.0);
  }
  t.next_states = t.states * system_a().transpose() + t.actions * system_b().transpose();
  return t;
}

double rms(const Eigen::MatrixXd& m) { return std::sqrt(m.squaredNorm() / static_cast<double>(m.rows())); }

MlpDynamicsParams small_params() {
  MlpDynamicsParams params;
  params.hidden_units = {32, 32};
  params.ensemble_size = 3;
  params.epochs = 60;
  params.learning_rate = 3e-3;
  return params;
}

TEST(MlpDynamics, EnsembleLearnsAKnownLinearSystem) {
  sim::RandomStream data_rng(1, "test/mlp/data");
  const Transitions train = linear_transitions(600, 1.0, data_rng);
  const Transitions validation = linear_transitions(300, 1.0, data_rng);
  sim::RandomStream rng(2, "test/mlp/train");
  const MlpDynamicsEnsemble model = MlpDynamicsEnsemble::train(train, small_params(), rng);
  ASSERT_EQ(model.ensemble_size(), 3);

  const Eigen::MatrixXd predicted = model.predict_batch(validation.states, validation.actions);
  const double error = rms(predicted - validation.next_states);
  const double no_change = rms(validation.states - validation.next_states);
  EXPECT_LT(error, 0.05 * no_change) << "error " << error << " vs predicting no change " << no_change;
  // Every member's training loss fell by at least a factor of 20.
  for (const auto& losses : model.epoch_losses()) EXPECT_LT(losses.back(), 0.05 * losses.front());
  // The members agree inside the data and disagree far outside it.
  const Eigen::MatrixXd inside = Eigen::RowVector3d(0.2, -0.1, 0.3), outside = Eigen::RowVector3d(8.0, -8.0, 8.0);
  const Eigen::MatrixXd action = Eigen::RowVector2d(0.5, -0.5);
  EXPECT_GT(model.ensemble_spread(outside, action).mean(), 10.0 * model.ensemble_spread(inside, action).mean());

  // Cost of one prediction: 3 members of (5*32 + 32*32 + 32*3) MACs, plus normalisation.
  const std::uint64_t member_macs = 5 * 32 + 32 * 32 + 32 * 3;
  EXPECT_EQ(model.cost_per_prediction().multiply_accumulates, 5u + 3u * (member_macs + 3u) + 3u);
  EXPECT_GT(model.training_ops().multiply_accumulates, 3u * 60u * 600u * 3u * member_macs);
}

TEST(MlpDynamics, RepeatsBitForBit) {
  auto train_once = [] {
    sim::RandomStream data_rng(3, "test/mlp/data");
    const Transitions train = linear_transitions(200, 1.0, data_rng);
    MlpDynamicsParams params = small_params();
    params.epochs = 5;
    sim::RandomStream rng(4, "test/mlp/train");
    return MlpDynamicsEnsemble::train(train, params, rng);
  };
  const MlpDynamicsEnsemble a = train_once(), b = train_once();
  const Eigen::MatrixXd states = Eigen::MatrixXd::Constant(4, 3, 0.25), actions = Eigen::MatrixXd::Constant(4, 2, -0.5);
  const Eigen::MatrixXd pa = a.predict_batch(states, actions), pb = b.predict_batch(states, actions);
  EXPECT_EQ(std::memcmp(pa.data(), pb.data(), sizeof(double) * 12), 0);
  EXPECT_EQ(a.epoch_losses(), b.epoch_losses());
  EXPECT_EQ(a.training_ops(), b.training_ops());
}

TEST(MlpDynamics, RefusesBadParams) {
  MlpDynamicsParams params;
  params.hidden_units = {16, 0};
  params.ensemble_size = 0;
  params.learning_rate = -1.0;
  const sim::Problems problems = params.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0], "hidden_units/1: expected an integer >= 1, got 0");
  EXPECT_EQ(problems[1], "ensemble_size: expected an integer >= 1, got 0");
  EXPECT_EQ(problems[2], "learning_rate: expected a finite number > 0, got -1");
  sim::RandomStream data_rng(1, "test/mlp/data");
  sim::RandomStream rng(1, "test/mlp/train");
  EXPECT_THROW(MlpDynamicsEnsemble::train(linear_transitions(10, 1.0, data_rng), params, rng), std::invalid_argument);
}

}  // namespace
}  // namespace mite::locomote

namespace mite::locomote {
namespace {

// The same linear system with observation noise whose sigma grows with |state 0|:
// 0.002 near s0 = 0, up to 0.05 at |s0| = 1.
Transitions noisy_transitions(int count, sim::RandomStream& rng) {
  Transitions t = linear_transitions(count, 1.0, rng);
  for (int i = 0; i < count; ++i) {
    const double sigma = 0.002 + 0.048 * std::abs(t.states(i, 0));
    for (int j = 0; j < 3; ++j) t.next_states(i, j) += rng.normal(0.0, sigma);
  }
  return t;
}

TEST(MlpDynamics, GaussianHeadLearnsHeteroscedasticNoise) {
  sim::RandomStream data_rng(5, "test/mlp/noisy");
  const Transitions train = noisy_transitions(1500, data_rng);
  MlpDynamicsParams params = small_params();
  params.probabilistic = true;
  params.epochs = 80;
  sim::RandomStream rng(6, "test/mlp/train");
  const MlpDynamicsEnsemble model = MlpDynamicsEnsemble::train(train, params, rng);
  EXPECT_TRUE(model.probabilistic());

  // Quiet region (s0 = 0) against loud region (s0 = 0.9): noise variance ratio ~ (0.045/0.002)^2.
  Eigen::MatrixXd quiet(1, 3), loud(1, 3);
  quiet << 0.0, 0.3, -0.2;
  loud << 0.9, 0.3, -0.2;
  const Eigen::MatrixXd action = Eigen::RowVector2d(0.2, 0.4);
  const Eigen::MatrixXd quiet_variance = model.predictive_variance(quiet, action);
  const Eigen::MatrixXd loud_variance = model.predictive_variance(loud, action);
  EXPECT_GT(loud_variance.mean(), 20.0 * quiet_variance.mean());
  // The loud region's predicted sigma is within a factor of 2 of the true 0.045.
  EXPECT_GT(std::sqrt(loud_variance.mean()), 0.0225);
  EXPECT_LT(std::sqrt(loud_variance.mean()), 0.09);
  // The mean still tracks the noise-free system.
  const Eigen::MatrixXd truth = loud * system_a().transpose() + action * system_b().transpose();
  EXPECT_LT((model.predict_batch(loud, action) - truth).norm(), 0.03);
  // The head doubles the last layer: 3 members of (5*32 + 32*32 + 32*6) MACs, plus normalisation.
  EXPECT_EQ(model.cost_per_prediction().multiply_accumulates, 5u + 3u * (5u * 32u + 32u * 32u + 32u * 6u + 3u) + 3u);
}

TEST(MlpDynamics, RefusesInvertedLogVarianceBounds) {
  MlpDynamicsParams params;
  params.probabilistic = true;
  params.min_log_variance = 2.0;
  params.max_log_variance = 1.0;
  const sim::Problems problems = params.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "max_log_variance: expected a number > min_log_variance (2), got 1");
}

// Saved and loaded, an ensemble predicts exactly what it did (means and variances), and the file
// holds each member's layers under member.K names.
TEST(MlpDynamics, SafetensorsRoundTripPredictsBitForBit) {
  sim::RandomStream data_rng(7, "test/mlp/roundtrip");
  const Transitions train = noisy_transitions(300, data_rng);
  MlpDynamicsParams params = small_params();
  params.probabilistic = true;
  params.epochs = 5;
  sim::RandomStream rng(8, "test/mlp/train");
  const MlpDynamicsEnsemble model = MlpDynamicsEnsemble::train(train, params, rng);
  const nn::SafetensorsFile file = model.to_safetensors();
  ASSERT_NE(file.find("member.0.0.weight"), nullptr);
  ASSERT_NE(file.find("member.2.4.bias"), nullptr);
  EXPECT_EQ(file.find("member.3.0.weight"), nullptr);

  const auto bytes = nn::serialise_safetensors(file);
  const MlpDynamicsEnsemble loaded = MlpDynamicsEnsemble::from_safetensors(nn::parse_safetensors(bytes, "memory"), "memory");
  EXPECT_EQ(loaded.ensemble_size(), 3);
  EXPECT_TRUE(loaded.probabilistic());
  const Eigen::MatrixXd before = model.predict_batch(train.states, train.actions);
  const Eigen::MatrixXd after = loaded.predict_batch(train.states, train.actions);
  ASSERT_EQ(before.rows(), after.rows());
  EXPECT_EQ(std::memcmp(before.data(), after.data(), sizeof(double) * static_cast<std::size_t>(before.size())), 0);
  const Eigen::MatrixXd v0 = model.predictive_variance(train.states, train.actions);
  const Eigen::MatrixXd v1 = loaded.predictive_variance(train.states, train.actions);
  EXPECT_EQ(std::memcmp(v0.data(), v1.data(), sizeof(double) * static_cast<std::size_t>(v0.size())), 0);
  EXPECT_EQ(loaded.cost_per_prediction().multiply_accumulates, model.cost_per_prediction().multiply_accumulates);
}

TEST(MlpDynamics, LoadRefusesAForeignOrIncompleteFile) {
  sim::RandomStream data_rng(9, "test/mlp/refuse");
  const Transitions train = linear_transitions(100, 1.0, data_rng);
  MlpDynamicsParams params = small_params();
  params.epochs = 1;
  sim::RandomStream rng(10, "test/mlp/train");
  const nn::SafetensorsFile good = MlpDynamicsEnsemble::train(train, params, rng).to_safetensors();

  nn::SafetensorsFile foreign = good;
  foreign.metadata.erase("mite.format");
  EXPECT_THROW(MlpDynamicsEnsemble::from_safetensors(foreign, "f.safetensors"), std::invalid_argument);

  nn::SafetensorsFile missing = good;
  missing.tensors.pop_back();
  try {
    MlpDynamicsEnsemble::from_safetensors(missing, "m.safetensors");
    FAIL() << "a missing tensor was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("m.safetensors (member 2)"), std::string::npos) << e.what();
  }

  nn::SafetensorsFile stray = good;
  stray.tensors.back().name = "member.7.4.bias";
  EXPECT_THROW(MlpDynamicsEnsemble::from_safetensors(stray, "s.safetensors"), std::invalid_argument);

  nn::SafetensorsFile huge = good;
  std::string settings = huge.metadata.at("mite.model");
  settings.replace(settings.find("\"ensemble_size\":3"), 17, "\"ensemble_size\":99999999");
  huge.metadata["mite.model"] = settings;
  EXPECT_THROW(MlpDynamicsEnsemble::from_safetensors(huge, "h.safetensors"), std::invalid_argument);
}

}  // namespace
}  // namespace mite::locomote
