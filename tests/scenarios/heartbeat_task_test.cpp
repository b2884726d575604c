// The toy task kind of docs/TASKS.md "Adding a task kind" (scenarios/tasks/heartbeat.cpp, one
// file and one word in MITE_TASK_KINDS): read, scheduled on its period, charged through the
// placement machinery, traced from ROBOT/TASK.
#include <gtest/gtest.h>

#include <fstream>

#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;
using nlohmann::json;

namespace {

const char* kScenario = R"({
  "name": "heartbeat", "duration_s": 1.0, "seed": 1,
  "robots": [{"name": "r", "kind": "body", "battery": {"capacity_j": 1.0},
              "prices": {"radio_tx_nj_per_bit": 10},
              "tasks": [{"kind": "heartbeat", "name": "beat", "period_s": 0.25, "bits": 1000, "placement": "offload"}]}]
})";

TEST(HeartbeatTask, RunsOnItsPeriodAndPaysForItsBitsUp) {
  const ScenarioConfig config = load_scenario_text(kScenario, "heartbeat.json");
  RunOptions options;
  options.out_dir = mite::testing::make_temp_dir("heartbeat") + "/out";
  options.write_trace = true;
  const json report = run_scenario(config, options).report;
  const json& task = report["robots"][0]["tasks"][0];
  EXPECT_EQ(task["name"], "beat");
  EXPECT_EQ(task["invocations"], 5);  // t = 0, 0.25, 0.5, 0.75, 1.0
  EXPECT_EQ(task["offloaded"], 5);
  EXPECT_GT(report["robots"][0]["energy"]["by_category"]["radio"].get<double>(), 0.0);
  int beats = 0;
  std::ifstream trace(options.out_dir + "/trace.jsonl");
  for (std::string line; std::getline(trace, line);)
    if (line.find("\"r/beat\"") != std::string::npos && line.find("\"beat\"", line.find("\"r/beat\"") + 8) != std::string::npos) ++beats;
  EXPECT_EQ(beats, task["delivered"].get<int>());
  EXPECT_GT(beats, 0);
}

TEST(HeartbeatTask, RefusesBitsOutOfRange) {
  std::string text = kScenario;
  text.replace(text.find("\"bits\": 1000"), 12, "\"bits\": 0");
  try {
    load_scenario_text(text, "heartbeat.json");
    FAIL() << "bits 0 was accepted";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_NE(e.problems()[0].find("/robots/0/tasks/0/bits"), std::string::npos) << e.problems()[0];
  }
}

}  // namespace
