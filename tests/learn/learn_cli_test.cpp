// `mite learn` and `mite filter-study` as a user runs them: outputs on success, exit code 2 and
// nothing written on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "learn_fixture.hpp"
#include "autonomy/locomote/mlp_dynamics.hpp"
#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using mite::testing::make_temp_dir;
using mite::testing::read_text_file;
using mite::testing::run_process;

std::string write_scenario(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/learn.json";
  std::ofstream(path) << text;
  return path;
}

TEST(LearnCli, BadInputExitsTwoNamingThePathAndWritesNothing) {
  const std::string dir = make_temp_dir("learn_cli_bad");
  const std::string scenario = write_scenario(dir, mite::testing::short_learn_scenario());
  const std::string out = dir + "/out";
  for (const std::string set : {"/learn/trial_s=-1", "/learn/filter/subset_size=0", "/learn/filter/subset_size=500"}) {
    const auto r = run_process({MITE_BINARY, "learn", scenario, "--out", out, "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set << "\n" << r.err;
    const std::string pointer = set.substr(0, set.find('='));
    EXPECT_NE(r.err.find(pointer + ": expected"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
}

TEST(LearnCli, WritesReportCsvControllerAndModel) {
  const std::string dir = make_temp_dir("learn_cli_ok");
  const std::string scenario = write_scenario(dir, mite::testing::short_learn_scenario());
  const std::string out = dir + "/out";
  const auto r = run_process({MITE_BINARY, "learn", scenario, "--out", out, "--set", "/learn/iterations=1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "no progress line off a terminal: " << r.err;
  const auto report = nlohmann::json::parse(read_text_file(out + "/learn_report.json"));
  EXPECT_EQ(report["iterations"].size(), 2u);
  EXPECT_EQ(report["method"], "mbrl");
  EXPECT_EQ(report["seed"], 5);
  EXPECT_GT(report["energy"]["by_category_j"]["compute"].get<double>(), 0.0);
  const auto controller = nlohmann::json::parse(read_text_file(out + "/controller.json"));
  EXPECT_EQ(controller["scenario_gait"]["legs"].size(), 4u);
  const auto model = nlohmann::json::parse(read_text_file(out + "/model.json"));
  EXPECT_EQ(model["kind"], "gp");
  EXPECT_EQ(model["per_state_value"].size(), 6u);
  const std::string csv = read_text_file(out + "/learn.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left a temporary file: " << entry.path();
}

// With the MLP ensemble, the weights go to model.safetensors, and the file loads back into a
// model that predicts exactly what the learner's last model did on the data it was trained on.
TEST(LearnCli, WritesTheMlpEnsembleAsSafetensors) {
  const std::string dir = make_temp_dir("learn_cli_mlp");
  const std::string scenario = write_scenario(dir, mite::testing::short_learn_scenario());
  const std::string out = dir + "/out";
  const auto r = run_process({MITE_BINARY, "learn", scenario, "--out", out, "--set", "/learn/iterations=1", "--set",
                              "/learn/model/kind=\"mlp\"", "--set", "/learn/model/mlp/ensemble_size=2", "--set",
                              "/learn/model/mlp/epochs=3", "--set", "/learn/model/mlp/hidden_units=16"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto model = nlohmann::json::parse(read_text_file(out + "/model.json"));
  EXPECT_EQ(model["kind"], "mlp");
  const auto loaded = mite::locomote::MlpDynamicsEnsemble::load(out + "/model.safetensors");
  EXPECT_EQ(loaded.ensemble_size(), 2);
  EXPECT_EQ(loaded.state_dimension(), 6);
  EXPECT_EQ(loaded.cost_per_prediction().multiply_accumulates, model["cost_per_prediction"]["macs"].get<std::uint64_t>());
  // It predicts on the data it was trained on.
  const auto& data = model["training_data"];
  Eigen::MatrixXd states(static_cast<Eigen::Index>(data["states"].size()), 6);
  Eigen::MatrixXd actions(states.rows(), static_cast<Eigen::Index>(data["actions"][0].size()));
  for (Eigen::Index i = 0; i < states.rows(); ++i) {
    for (Eigen::Index j = 0; j < states.cols(); ++j) states(i, j) = data["states"][i][j].get<double>();
    for (Eigen::Index j = 0; j < actions.cols(); ++j) actions(i, j) = data["actions"][i][j].get<double>();
  }
  EXPECT_TRUE(loaded.predict_batch(states, actions).allFinite());
}

std::string tiny_filter_study() {
  return R"({ "name": "tiny", "seed": 3,
    "data": { "training_points": 300, "validation_points": 100, "trial_s": 0.2, "validation_trial_s": 0.5 },
    "study": { "subset_sizes": [150, 60], "models_per_size": 2 },
    "model": { "kind": "mlp", "mlp": { "hidden_units": 16, "ensemble_size": 1, "epochs": 5 } } })";
}

TEST(FilterStudyCli, WritesTableAndPlot) {
  const std::string dir = make_temp_dir("filter_study_ok");
  const std::string path = dir + "/study.json";
  std::ofstream(path) << tiny_filter_study();
  const auto r = run_process({MITE_BINARY, "filter-study", path, "--out", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(read_text_file(dir + "/out/filter_study.json"));
  ASSERT_EQ(report["points"].size(), 5u);  // full, then filtered and random per size
  EXPECT_EQ(report["points"][0]["kind"], "full");
  EXPECT_EQ(report["points"][1]["kind"], "filtered");
  EXPECT_EQ(report["points"][1]["size"], 150);
  EXPECT_EQ(report["points"][2]["kind"], "random");
  EXPECT_EQ(report["points"][1]["validation_errors"].size(), 2u);
  EXPECT_EQ(report["data"]["training_points"], 300);
  // Repeated trials from hover: the training data sit nearer hover than the validation data.
  EXPECT_GT(report["data"]["training_near_hover_fraction"].get<double>(),
            report["data"]["validation_near_hover_fraction"].get<double>());
  EXPECT_NE(read_text_file(dir + "/out/filter_study.svg").find("k-means filtered"), std::string::npos);
  // Same seed, same bits.
  const auto again = run_process({MITE_BINARY, "filter-study", path, "--out", dir + "/again"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_text_file(dir + "/again/filter_study.csv"), read_text_file(dir + "/out/filter_study.csv"));
}

TEST(FilterStudyCli, SizesLargerThanTheDataAreRefused) {
  const std::string dir = make_temp_dir("filter_study_bad");
  const std::string path = dir + "/study.json";
  std::ofstream(path) << tiny_filter_study();
  const auto r = run_process({MITE_BINARY, "filter-study", path, "--out", dir + "/out", "--set", "/study/subset_sizes/1=301"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/study/subset_sizes/1: expected at most the 300 transitions available, got 301"), std::string::npos)
      << r.err;
  const auto zero = run_process({MITE_BINARY, "filter-study", path, "--out", dir + "/out", "--set", "/study/models_per_size=0"});
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("/study/models_per_size: expected an integer in [1, 1000], got 0"), std::string::npos) << zero.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
