// The estimator task (scenarios/tasks/estimator.cpp): a quadrotor with no mission, in "control":
// "mission", holds its start on its own IMU (and altimeter) estimate. Its accelerometer's bias
// walk is raised (0.01 m/s^3/sqrt(Hz), the default 0.003) so that dead reckoning drifts in 4 s:
// the controllers keep the estimate at the start and the true body drifts away, which only
// happens when they fly on the estimate. Without the task they fly on the truth and stay put.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;
using nlohmann::json;

namespace {

const Eigen::Vector3d kStart{0, 0, 0.45};

json hover_scenario(bool estimator, bool altimeter) {
  json robot = {{"name", "cf"},
                {"kind", "quadrotor"},
                {"control", "mission"},
                {"position_m", {kStart.x(), kStart.y(), kStart.z()}},
                {"imu", {{"enabled", true}, {"rate_hz", 500}, {"accel_bias_walk_m_s3_rt_hz", 0.01}}},
                {"altimeter", {{"enabled", altimeter}}},
                {"tasks", json::array()}};
  if (estimator) robot["tasks"].push_back({{"name", "estimate"}, {"kind", "estimator"}, {"period_s", 0.1}});
  return {{"name", "estimator_hover"}, {"seed", 3}, {"duration_s", 4.0}, {"physics", {{"dt_s", 0.001}}}, {"robots", json::array({robot})}};
}

struct Hover {
  Eigen::Vector3d truth{0, 0, 0};     // the last "state" record
  Eigen::Vector3d estimate{0, 0, 0};  // the last "estimate" record
  int estimates = 0;
  json row;  // robots[0].estimator[0]
};

Hover hover(bool estimator, bool altimeter) {
  const std::string dir = mite::testing::make_temp_dir("estimator_task");
  std::ofstream(dir + "/hover.json") << hover_scenario(estimator, altimeter).dump();
  const auto r = run_process({MITE_BINARY, "run", dir + "/hover.json", "--out", dir + "/out", "--quiet", "--trace"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Hover h;
  if (r.exit_code != 0) return h;
  std::istringstream trace(read_text_file(dir + "/out/trace.jsonl"));
  for (std::string line; std::getline(trace, line);) {
    const json record = json::parse(line);
    if (!record.contains("values")) continue;
    const json& v = record.at("values");
    if (record["kind"] == "state") h.truth = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
    if (record["kind"] == "estimate") {
      h.estimate = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
      ++h.estimates;
    }
  }
  const json report = json::parse(read_text_file(dir + "/out/report.json"));
  const json& rows = report["robots"][0]["estimator"];  // every robot has the section, empty without the task
  if (!rows.empty()) h.row = rows[0];
  std::filesystem::remove_all(dir);
  return h;
}

}  // namespace

// Measured (seed 3): the estimate ends 1 cm from the start, the body 13 cm from it (mostly
// height: the drifting estimate says it climbs, so the controllers let it sink).
TEST(EstimatorTask, TheControllersHoldTheEstimateNotTheTruth) {
  const Hover on_estimate = hover(true, false);
  EXPECT_EQ(on_estimate.estimates, 41);  // at 0, 0.1, ..., 4 s
  EXPECT_LT((on_estimate.estimate - kStart).norm(), 0.03);
  EXPECT_GT((on_estimate.truth - kStart).norm(), 0.08);
  ASSERT_TRUE(on_estimate.row.is_object());
  EXPECT_EQ(on_estimate.row["imu_samples"], 2001);
  EXPECT_EQ(on_estimate.row["poses"], 0);
  EXPECT_NEAR(on_estimate.row["position_error_m"].get<double>(), (on_estimate.estimate - on_estimate.truth).norm(), 0.01);

  const Hover on_truth = hover(false, false);
  EXPECT_EQ(on_truth.estimates, 0);
  EXPECT_TRUE(on_truth.row.is_null());
  EXPECT_LT((on_truth.truth - kStart).norm(), 0.005);
}

// With the altimeter the height error stays small, so the body holds its height (measured:
// below 1 cm); the horizontal drift is the IMU's alone.
TEST(EstimatorTask, TheAltimeterHoldsTheEstimatedHeight) {
  const Hover h = hover(true, true);
  ASSERT_TRUE(h.row.is_object());
  EXPECT_EQ(h.row["altimeter_readings"], 201);  // 50 Hz for 4 s
  EXPECT_LT(h.row["height_error_m"].get<double>(), 0.02);
  EXPECT_NEAR(h.truth.z(), kStart.z(), 0.03);
}

// A mission keeps its own estimator: an estimator task beside it is refused by its path.
TEST(EstimatorTask, BesideAMissionItIsRefusedByItsPath) {
  json scenario = json::parse(read_text_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore_quadrotor_mission.json"));
  scenario["robots"][0]["tasks"].push_back({{"name", "estimate"}, {"kind", "estimator"}, {"period_s", 0.1}});
  const std::string dir = std::string(MITE_SOURCE_DIR) + "/scenarios/examples";
  const std::string file = mite::testing::make_temp_dir("estimator_task") + "/beside_mission.json";
  // Relative paths of the scenario resolve against its folder: keep the weights' path absolute.
  for (auto& task : scenario["robots"][0]["tasks"])
    if (task.contains("weights")) task["weights"] = dir + "/" + task["weights"].get<std::string>();
  std::ofstream(file) << scenario.dump();
  const auto r = run_process({MITE_BINARY, "validate", file});
  EXPECT_EQ(r.exit_code, 2);
  const std::string path = "/robots/0/tasks/" + std::to_string(scenario["robots"][0]["tasks"].size() - 1) + "/kind";
  EXPECT_NE(r.err.find(path + ": the robot's mission keeps its own estimator"), std::string::npos) << r.err;
  std::filesystem::remove_all(std::filesystem::path(file).parent_path());
}
