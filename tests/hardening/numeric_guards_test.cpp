// Numeric guards at the source (docs/RELIABILITY.md): a visual-odometry pose or a network
// output that is NaN or infinite stops the run with a message naming the robot, the task and
// the simulated time; `mite run` exits 3 and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "autonomy/nn/safetensors.hpp"
#include "scenarios/tasks/numeric_guards.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

namespace {

using mite::scenarios::check_classifier_output;
using mite::scenarios::check_vo_pose;
using mite::scenarios::SimulationFailure;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the SimulationFailure `f` throws, or "" if it throws nothing.
template <class F>
std::string failure_of(F f) {
  try {
    f();
  } catch (const SimulationFailure& e) {
    return e.what();
  }
  return "";
}

TEST(NumericGuards, AFinitePosePasses) {
  mite::navigate::Pose pose = mite::navigate::Pose::Identity();
  pose.translation() << 1e300, -2.0, 0.5;
  EXPECT_EQ(failure_of([&] { check_vo_pose(pose, "scout", "vo", 0); }), "");
}

TEST(NumericGuards, ANonFiniteTranslationOrRotationStopsTheRunNamingRobotTaskAndTime) {
  mite::navigate::Pose nan_translation = mite::navigate::Pose::Identity();
  nan_translation.translation() << 0.1, kNan, 0.0;
  const std::string m = failure_of([&] { check_vo_pose(nan_translation, "scout", "vo", 1'500'000'000); });
  EXPECT_NE(m.find("visual odometry diverged: robot 'scout', task 'vo' at t = 1.500000000 s: the pose is not finite"),
            std::string::npos) << m;
  EXPECT_NE(m.find("entry (1, 3) is nan"), std::string::npos) << m;

  mite::navigate::Pose inf_rotation = mite::navigate::Pose::Identity();
  inf_rotation.linear()(2, 0) = -kInf;
  const std::string r = failure_of([&] { check_vo_pose(inf_rotation, "r2", "odometry", 7); });
  EXPECT_NE(r.find("robot 'r2', task 'odometry' at t = 0.000000007 s"), std::string::npos) << r;
  EXPECT_NE(r.find("entry (2, 0) is -inf"), std::string::npos) << r;
}

TEST(NumericGuards, FiniteNetworkOutputPasses) {
  mite::classify::FrameClassification answer;
  answer.logits = {-3.0f, 2.0f, std::numeric_limits<float>::max()};
  answer.probabilities = {0.0f, 0.0f, 1.0f};
  EXPECT_EQ(failure_of([&] { check_classifier_output(answer, "rig", "classifier", 0); }), "");
}

TEST(NumericGuards, ANonFiniteLogitOrProbabilityStopsTheRun) {
  mite::classify::FrameClassification answer;
  answer.logits = {0.5f, 1.0f, static_cast<float>(kNan)};
  answer.probabilities = {0.2f, 0.8f, 0.0f};
  const std::string m = failure_of([&] { check_classifier_output(answer, "rig", "classifier", 2'000'000'000); });
  EXPECT_NE(m.find("network output is not finite: robot 'rig', task 'classifier' at t = 2.000000000 s: logit 2 of 3 is nan"),
            std::string::npos) << m;

  // A logit of -inf leaves the probabilities finite; it is refused all the same.
  answer.logits = {-static_cast<float>(kInf), 1.0f, 0.0f};
  EXPECT_NE(failure_of([&] { check_classifier_output(answer, "rig", "classifier", 0); }).find("logit 0 of 3 is -inf"),
            std::string::npos);

  answer.logits = {0.0f, 1.0f, 0.0f};
  answer.probabilities = {0.2f, static_cast<float>(kInf), 0.0f};
  EXPECT_NE(failure_of([&] { check_classifier_output(answer, "rig", "classifier", 0); }).find("probability 1 of 3 is inf"),
            std::string::npos);
}

// The whole path, for real: the shipped classifier with one NaN in its last layer's bias makes
// every logit of that class NaN on the first frame that shows a card.
TEST(NumericGuards, ANaNWeightStopsTheRunWithExitCodeThreeAndWritesNothing) {
  const std::string dir = mite::testing::make_temp_dir("nan_weight");
  auto weights = mite::nn::read_safetensors(std::string(MITE_SOURCE_DIR) + "/models/microbotnet-x032-fashion-mnist/weights.safetensors");
  bool poisoned = false;
  for (auto& t : weights.tensors)
    if (t.name == "classifier.1.bias") {
      ASSERT_FALSE(t.f32.empty());
      t.f32[3] = std::numeric_limits<float>::quiet_NaN();
      poisoned = true;
    }
  ASSERT_TRUE(poisoned) << "the shipped model has no classifier.1.bias";
  mite::nn::write_safetensors(dir + "/nan.safetensors", weights);

  std::string scenario = mite::testing::read_text_file(std::string(MITE_SOURCE_DIR) + "/tests/scenarios/data/classify_cards.json");
  scenario.replace(scenario.find("WEIGHTS"), 7, dir + "/nan.safetensors");
  std::ofstream(dir + "/scenario.json") << scenario;

  const std::string out = dir + "/out";
  const auto r = mite::testing::run_process({MITE_BINARY, "run", dir + "/scenario.json", "--out", out, "--trace", "--frames", "3"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("network output is not finite: robot 'rig', task 'classifier' at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("logit 3 of 10 is nan"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "a failed run leaves no files (report, trace, frames)";

  // The same scenario with the shipped weights runs: the NaN, not the scenario, failed it.
  std::string good = scenario;
  good.replace(good.find(dir + "/nan.safetensors"), (dir + "/nan.safetensors").size(),
               std::string(MITE_SOURCE_DIR) + "/models/microbotnet-x032-fashion-mnist/weights.safetensors");
  std::ofstream(dir + "/good.json") << good;
  const auto ok = mite::testing::run_process({MITE_BINARY, "run", dir + "/good.json", "--out", dir + "/good"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(NumericGuards, AnEnergyTotalBeyondInt64StopsTheRunWithExitCodeThree) {
  // 1e5 W for 1 s is 1e5 J, beyond the +-9223 J that int64 femtojoules hold: the books cannot go
  // on, so the run fails (exit 3) instead of ending with a wrapped or saturated total.
  const std::string dir = mite::testing::make_temp_dir("energy_overflow");
  const std::string scenario = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/slide.json";
  const auto r = mite::testing::run_process(
      {MITE_BINARY, "run", scenario, "--out", dir + "/out", "--set", "/robots/0/prices/idle_power_w=1e5"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("mite: simulation failed: at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not fit in int64 femtojoules"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  // A draw too large for a double is not finite, and fails the same way.
  const auto inf = mite::testing::run_process(
      {MITE_BINARY, "run", scenario, "--out", dir + "/inf", "--set", "/robots/0/prices/idle_power_w=1e300"});
  EXPECT_EQ(inf.exit_code, 3) << inf.err;
  EXPECT_NE(inf.err.find("is not finite"), std::string::npos) << inf.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/inf"));
}

}  // namespace
