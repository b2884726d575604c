// A short model-based RL run with the walker in the simulator: it must walk further than the
// scenario's own gait, book every learning MAC on the robot's account, and repeat bit for bit.
#include <gtest/gtest.h>

#include <algorithm>

#include "learn_fixture.hpp"
#include "scenarios/learn/learn_report.hpp"
#include "scenarios/learn/learn_run.hpp"
#include "scenarios/learn/learn_scenario.hpp"

namespace mite::scenarios {
namespace {

LearnScenario short_scenario(const std::vector<std::string>& sets = {}) {
  return load_learn_scenario_text(testing::short_learn_scenario(), "test.json", sets, std::nullopt);
}

std::string report_without_wall_time(const LearnScenario& s, const LearnRunResult& r) {
  nlohmann::json j = learn_report_json(s, r, 0.0);
  return j.dump();
}

class ShortMbrlRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new LearnScenario(short_scenario());
    result_ = new LearnRunResult(run_learning(*scenario_, {}));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete scenario_;
  }
  static LearnScenario* scenario_;
  static LearnRunResult* result_;
};
LearnScenario* ShortMbrlRun::scenario_ = nullptr;
LearnRunResult* ShortMbrlRun::result_ = nullptr;

TEST_F(ShortMbrlRun, DistilledGaitsWalkFurtherThanTheInitialGait) {
  const LearnRunResult& r = *result_;
  ASSERT_EQ(r.iterations.size(), 4u);  // the random gaits, then 3 MBRL iterations
  ASSERT_EQ(r.trials.size(), 7u);
  double best_distilled = -1.0;
  for (const auto& t : r.trials)
    if (t.iteration >= 1) best_distilled = std::max(best_distilled, t.forward_distance_m);
  EXPECT_GT(best_distilled, r.initial_gait_distance_m) << "initial " << r.initial_gait_distance_m;
  EXPECT_GT(best_distilled, 0.0);
  EXPECT_GE(r.best_distance_m, best_distilled);
}

TEST_F(ShortMbrlRun, FollowsAlgorithmOne) {
  const auto& its = result_->iterations;
  EXPECT_EQ(its[0].transitions_received, 40);  // 4 random trials x 10 intervals
  EXPECT_FALSE(its[1].filtered);                // the first model trains on all of D
  EXPECT_EQ(its[1].transitions_stored, 40);
  EXPECT_TRUE(its[2].filtered);                 // 50 aggregated > 40: k-means keeps 40
  EXPECT_EQ(its[2].transitions_aggregated, 50);
  EXPECT_EQ(its[2].transitions_stored, 40);
  for (std::size_t i = 1; i < its.size(); ++i) {
    EXPECT_TRUE(its[i].predicted_forward_distance_m.has_value());
    EXPECT_GT(its[i].training_ops.multiply_accumulates, 0u);
    EXPECT_GT(its[i].distill_ops.model_predictions, 0u);
    EXPECT_GT(its[i].learn_latency_s, 0.0);  // learning takes simulated time
    EXPECT_GT(its[i].sim_time_s, its[i - 1].sim_time_s + 0.5);
  }
  EXPECT_GT(its[2].filter_ops.multiply_accumulates, 0u);
}

TEST_F(ShortMbrlRun, EveryLearningMacIsOnTheRobotsAccount) {
  std::uint64_t macs = 0, elementwise = 0;
  for (const auto& it : result_->iterations) {
    macs += it.filter_ops.multiply_accumulates + it.training_ops.multiply_accumulates + it.distill_ops.multiply_accumulates;
    elementwise += it.filter_ops.elementwise + it.training_ops.elementwise + it.distill_ops.elementwise;
  }
  const auto& ledger = result_->account.ledger();
  const auto* learn_macs = ledger.find(energy::Category::compute, "learn", energy::Unit::mac_fp32);
  const auto* learn_ops = ledger.find(energy::Category::compute, "learn", energy::Unit::elementwise_op);
  ASSERT_NE(learn_macs, nullptr);
  ASSERT_NE(learn_ops, nullptr);
  EXPECT_EQ(static_cast<std::uint64_t>(learn_macs->count), macs);
  EXPECT_EQ(static_cast<std::uint64_t>(learn_ops->count), elementwise);
  // Gait generation: 4 legs x 2 joints x 2 MACs per physics step, 1000 steps per trial, 7 trials.
  const auto* gait_macs = ledger.find(energy::Category::compute, "gait", energy::Unit::mac_fp32);
  ASSERT_NE(gait_macs, nullptr);
  EXPECT_EQ(gait_macs->count, 16 * 1000 * 7);
  EXPECT_GT(ledger.category_total(energy::Category::actuation), 0);
  double work = 0.0;
  for (const auto& t : result_->trials) work += t.actuation_work_j;
  // Actuation is booked as mechanical work / efficiency (0.1).
  EXPECT_NEAR(static_cast<double>(ledger.category_total(energy::Category::actuation)) / 1e15, work / 0.1, 1e-9);
}

TEST_F(ShortMbrlRun, RepeatsBitForBitWithTheSameSeed) {
  const LearnRunResult again = run_learning(*scenario_, {});
  EXPECT_EQ(report_without_wall_time(*scenario_, again), report_without_wall_time(*scenario_, *result_));
  EXPECT_EQ(learn_csv(again), learn_csv(*result_));
  EXPECT_EQ(again.model.dump(), result_->model.dump());
  EXPECT_EQ(controller_json(*scenario_, again).dump(), controller_json(*scenario_, *result_).dump());
}

TEST(LearnRun, AnotherSeedGivesOtherTrials) {
  const LearnScenario a = load_learn_scenario_text(testing::short_learn_scenario(), "t.json",
                                                   {"/learn/iterations=1", "/learn/method=random_search"}, 1);
  const LearnScenario b = load_learn_scenario_text(testing::short_learn_scenario(), "t.json",
                                                   {"/learn/iterations=1", "/learn/method=random_search"}, 2);
  EXPECT_NE(learn_csv(run_learning(a, {})), learn_csv(run_learning(b, {})));
}

TEST(LearnRun, RandomSearchRunsAsManyTrialsAndStoresNoData) {
  const LearnScenario s = short_scenario({"/learn/method=random_search"});
  const LearnRunResult r = run_learning(s, {});
  EXPECT_EQ(r.trials.size(), 7u);
  EXPECT_TRUE(r.model.is_null());
  for (const auto& it : r.iterations) {
    EXPECT_EQ(it.transitions_stored, 0);
    EXPECT_EQ(it.training_ops.multiply_accumulates, 0u);
  }
  EXPECT_EQ(r.account.ledger().find(energy::Category::compute, "learn", energy::Unit::mac_fp32), nullptr);
}

TEST(LearnRun, OffloadedLearningPaysRadioNotComputeAndLearnsTheSame) {
  const std::vector<std::string> sets = {"/learn/iterations=2"};
  std::vector<std::string> offload_sets = sets;
  offload_sets.push_back("/learn/placement=offload");
  const LearnRunResult onboard = run_learning(short_scenario(sets), {});
  const LearnRunResult offload = run_learning(short_scenario(offload_sets), {});
  const auto& ledger = offload.account.ledger();
  EXPECT_EQ(ledger.find(energy::Category::compute, "learn", energy::Unit::mac_fp32), nullptr);
  EXPECT_GT(ledger.category_total(energy::Category::radio), 0);
  ASSERT_EQ(offload.trials.size(), onboard.trials.size());
  for (std::size_t i = 0; i < offload.trials.size(); ++i)
    EXPECT_EQ(offload.trials[i].forward_distance_m, onboard.trials[i].forward_distance_m);
  EXPECT_GT(offload.iterations[1].base_station_energy_j, 0.0);
  EXPECT_EQ(offload.iterations[1].offload_estimate_j, onboard.iterations[1].offload_estimate_j);
  EXPECT_EQ(offload.iterations[1].onboard_estimate_j, onboard.iterations[1].learn_energy_j);
}

TEST(LearnRun, RandomTrialsCanSwitchGaitsForMoreDistinctActions) {
  const LearnRunResult r = run_learning(short_scenario({"/learn/iterations=1", "/learn/random_gait_hold_s=0.25"}), {});
  ASSERT_EQ(r.trials.size(), 5u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.trials[static_cast<std::size_t>(i)].gait_segments, 2);
  EXPECT_EQ(r.trials[4].gait_segments, 1);
  EXPECT_EQ(r.best_trial, 4);  // only trials that held one gait are candidates
  const auto& actions = r.model["training_data"]["actions"];
  ASSERT_EQ(actions.size(), 40u);
  EXPECT_EQ(actions[0], actions[4]);  // intervals 0..4 of trial 0: its first gait
  EXPECT_NE(actions[4], actions[5]);  // interval 5: the second
  EXPECT_EQ(actions[5], actions[9]);
  EXPECT_NE(actions[9], actions[10]);  // the next trial
}

TEST(LearnRun, MlpModelLearnsAndIsReported) {
  const LearnRunResult r = run_learning(
      short_scenario({"/learn/iterations=1", "/learn/model/kind=mlp", "/learn/model/mlp/epochs=10",
                      "/learn/model/mlp/ensemble_size=2", "/learn/model/mlp/hidden_units=16"}),
      {});
  EXPECT_EQ(r.model["kind"], "mlp");
  EXPECT_EQ(r.model["ensemble_size"], 2);
  EXPECT_EQ(r.model["training_data"]["states"].size(), 40u);
  EXPECT_GT(r.iterations[1].training_ops.multiply_accumulates, 0u);
}

}  // namespace
}  // namespace mite::scenarios
