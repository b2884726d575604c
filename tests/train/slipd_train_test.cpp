// `mite train` with a Leaky-SLIPD config: views rendered along a rig's path, ground-truth
// correspondences from the depth pass, the trained mask written where a scenario loads it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "autonomy/navigate/slipd_mask_io.hpp"
#include "scenarios/train/slipd_train.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kScenario = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/visual_odometry.json";

// A small config: 9 views over the first 3 s, 250 pixels a pair, short training.
// `evaluation` replaces the /evaluation object (a key twice in one object is refused).
std::string write_config(const std::string& dir, const std::string& output, const std::string& extra = "",
                         const std::string& evaluation = R"({"random_masks": 6})") {
  const std::string path = dir + "/slipd.json";
  std::ofstream(path) << R"({"kind": "slipd", "scenario": ")" << kScenario << R"(", "output": ")" << output << R"(",
    "views": {"frames": 9, "pair_gap": 1, "end_s": 3.0, "points_per_pair": 250},
    "training": {"epochs": 12, "finetune_epochs": 6, "seed": 3},
    "evaluation": )" << evaluation << R"(,
    "progress": false)" << extra << "}\n";
  return path;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(SlipdTrain, RenderedCorrespondencesGiveAnEightTapMaskThatLoadsInAScenarioAndRepeatsBitForBit) {
  const std::string dir = mite::testing::make_temp_dir("slipd-train");
  const std::string config_path = write_config(dir, dir + "/model");
  ASSERT_TRUE(is_slipd_train_config(config_path));
  const SlipdTrainConfig config = read_slipd_train_config(config_path);
  std::ostringstream log;
  const SlipdTrainOutcome outcome = run_slipd_training(config, log);

  const auto mask = mite::navigate::load_slipd_mask(outcome.mask_path, 7);
  EXPECT_EQ(mask.nonzero_count(), 8u);
  EXPECT_EQ(mask.weights, outcome.result.mask.weights);
  const json& report = outcome.report;
  EXPECT_GT(report["correspondences"]["pairs"].get<int>(), 200);
  EXPECT_GT(report["correspondences"]["occluded"].get<int>() + report["correspondences"]["outside"].get<int>(), 0);
  EXPECT_EQ(report["history"].size(), 18u);  // one row per epoch, dense then fine-tuning
  EXPECT_LT(report["objective"]["final"]["score_difference"].get<double>(), report["objective"]["initial"]["score_difference"].get<double>());
  const double learned = report["repeatability"]["learned"].get<double>();
  const double random_mean = report["repeatability"]["random_mean"].get<double>();
  std::printf("held-out repeatability: learned %.3f, random mean %.3f (best %.3f)\n", learned, random_mean,
              report["repeatability"]["random_best"].get<double>());
  // Measured, not asserted to favour the learned mask: with this short config (9 views, 12 + 6
  // epochs) the learned mask repeats less than random 8-tap masks on average (measured 0.547 vs
  // 0.629 in the textured-wall world of commit 43f5e7c); the shipped config's mask repeats more
  // (0.700 vs 0.651, models/README.md). What must hold is that both were measured on enough
  // visible keypoints, once per random mask.
  EXPECT_GE(learned, 0.0);
  EXPECT_LE(learned, 1.0);
  EXPECT_GT(random_mean, 0.0);
  EXPECT_EQ(report["repeatability"]["random"].size(), 6u);
  EXPECT_GE(report["repeatability"]["fast_threshold_10"].get<double>(), 0.0);
  EXPECT_LE(report["repeatability"]["fast_threshold_10"].get<double>(), 1.0);
  EXPECT_GT(report["repeatability"]["learned_testable"].get<int>(), 40);
  const std::string csv = mite::testing::read_text_file(dir + "/model/training.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 19);

  // The mask loads in a scenario and drives its visual odometry.
  LoadOptions options;
  options.overrides.push_back(parse_override("/robots/0/tasks/0/detector=\"slipd\""));
  options.overrides.push_back(parse_override("/robots/0/tasks/0/slipd_mask=\"" + outcome.mask_path + "\""));
  options.overrides.push_back(parse_override("/duration_s=1"));
  const ScenarioConfig scenario = load_scenario_file(kScenario, options);
  RunOptions run;
  run.out_dir = dir + "/run";
  const RunResult result = run_scenario(scenario, run);
  const json& nav = result.report["robots"][0]["navigation"][0];
  EXPECT_EQ(nav["detector"], "slipd");
  EXPECT_GT(nav["pose_updates"].get<int>(), 0);

  // Same config and seed: the same bits.
  const std::string again = write_config(dir, dir + "/model-again");
  run_slipd_training(read_slipd_train_config(again), log);
  EXPECT_EQ(file_bytes(dir + "/model/mask.txt"), file_bytes(dir + "/model-again/mask.txt"));
  EXPECT_EQ(file_bytes(dir + "/model/training.csv"), file_bytes(dir + "/model-again/training.csv"));
}

TEST(SlipdTrain, BadConfigsAreRefusedByJsonPathWithExitTwoAndNothingWritten) {
  const std::string dir = mite::testing::make_temp_dir("train-bad");
  const std::string output = dir + "/model";
  struct Case {
    std::string extra;
    std::string expected;
    std::string evaluation = R"({"random_masks": 6})";
  };
  const std::vector<Case> cases = {
      {R"(, "trainig": {})", "/trainig: unknown key"},
      {"", "/evaluation/keep: expected an integer in [1, 100000]", R"({"random_masks": 6, "keep": 0})"},
      {R"(, "progress": true)", "/progress: duplicate key"},
      {R"(, "correspondences": {"relative_depth_tolerance": -1})", "/correspondences/relative_depth_tolerance"},
      {R"(, "robot": "nobody")", "/robot: the scenario has no robot \"nobody\""},
  };
  for (const auto& c : cases) {
    const std::string path = write_config(dir, output, c.extra, c.evaluation);
    const auto r = mite::testing::run_process({MITE_BINARY, "train", path});
    EXPECT_EQ(r.exit_code, 2) << c.extra << "\n" << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.expected << "\n" << r.err;
    EXPECT_FALSE(fs::exists(output)) << c.extra;
  }
  // Views that leave no held-out pair, a training value out of range, a scenario that is not there.
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {R"({"kind": "slipd", "scenario": "absent.json", "output": "x"})", "/scenario: "},
           {R"({"kind": "slipd", "scenario": ")" + kScenario + R"(", "views": {"frames": 3, "pair_gap": 2}})", "/views/pair_gap"},
           {R"({"kind": "slipd", "scenario": ")" + kScenario + R"(", "training": {"patch_size": 6}})", "/training/patch_size"},
           {R"({"kind": "slipd", "scenario": ")" + kScenario + R"(", "views": {"end_s": 99}})", "/views/end_s"},
           {R"({"kind": "slipd"})", "/scenario: missing"},
           {R"({"kind": "slip"})", "/kind: expected \"slipd\""}}) {
    const std::string path = dir + "/case.json";
    std::ofstream(path) << text;
    const auto r = mite::testing::run_process({MITE_BINARY, "train", path});
    EXPECT_EQ(r.exit_code, 2) << text << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << expected << "\n" << r.err;
  }
  // A classifier config (no /kind) still goes to the classifier trainer, which names its own keys.
  const std::string classifier = dir + "/classifier.json";
  std::ofstream(classifier) << R"({"model": {"family": "microbotnet"}, "modle": 1})";
  const auto r = mite::testing::run_process({MITE_BINARY, "train", classifier});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.find("slipd"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("modle"), std::string::npos) << r.err;
}

// docs/MODELS.md documents every key a SLIPD training config reads.
TEST(Docs, EverySlipdTrainingKeyIsDocumented) {
  std::set<std::string> patterns;
  read_slipd_train_config(std::string(MITE_SOURCE_DIR) + "/models/slipd-visual-odometry.json", &patterns);
  std::ifstream in(std::string(MITE_SOURCE_DIR) + "/docs/MODELS.md");
  std::stringstream doc;
  doc << in.rdbuf();
  ASSERT_FALSE(patterns.empty());
  for (const auto& p : patterns)
    EXPECT_NE(doc.str().find("`" + p + "`"), std::string::npos) << p << " is not documented in docs/MODELS.md";
}
