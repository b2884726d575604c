// What a task reports is what happened to it: the energy the ledger booked for it
// (retransmissions included), the latency of the results the robot received, and the results
// the radio lost, which are never scored as classifications or used as poses. And a battery
// gives exactly its capacity, never a femtojoule more.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;
using nlohmann::json;

namespace {

struct RunOutput {
  json report;
  std::vector<json> trace;
  std::string out;
};

RunOutput run_file(const std::string& file, const std::vector<std::string>& sets) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  const auto config = load_scenario_file(file, options);
  RunOptions run;
  run.out_dir = mite::testing::make_temp_dir("accounting") + "/out";
  run.write_trace = true;
  RunOutput out;
  out.report = run_scenario(config, run).report;
  out.out = run.out_dir;
  std::ifstream trace(run.out_dir + "/trace.jsonl");
  for (std::string line; std::getline(trace, line);) out.trace.push_back(json::parse(line));
  return out;
}

// Runs of the accounting scenario, kept for the tests that look at the same run.
const RunOutput& run_accounting(const std::vector<std::string>& sets) {
  static std::map<std::vector<std::string>, RunOutput> runs;
  auto it = runs.find(sets);
  if (it == runs.end())
    it = runs.emplace(sets, run_file(std::string(MITE_SOURCE_DIR) + "/tests/scenarios/data/offload_accounting.json", sets)).first;
  return it->second;
}

std::string loss(double p) {
  std::ostringstream s;
  s << "/robots/0/radio/loss_probability=" << p;
  return s.str();
}

// Sum over tasks of what they report paid, plus every ledger entry no task made (the camera's
// pixels, the IMU, idle, actuation): the ledger's total, to the femtojoule.
void expect_tasks_and_the_rest_make_the_ledger(const json& robot, const std::string& what) {
  std::set<std::string> task_names;
  std::int64_t tasks_fj = 0;
  double tasks_j = 0.0;
  for (const auto& t : robot["tasks"]) {
    task_names.insert(t["name"].get<std::string>());
    tasks_fj += t["actual_fj"].get<std::int64_t>();
    tasks_j += t["energy_j"]["actual"].get<double>();
  }
  std::int64_t rest_fj = 0;
  for (const auto& c : robot["energy"]["components"]) {
    const bool a_tasks = c["category"] == "radio" || (c["category"] == "compute" && task_names.count(c["component"].get<std::string>()));
    if (!a_tasks) rest_fj += c["femtojoules"].get<std::int64_t>();
  }
  EXPECT_GT(rest_fj, 0) << what;
  EXPECT_EQ(tasks_fj + rest_fj, robot["energy"]["total_fj"].get<std::int64_t>()) << what;
  EXPECT_NEAR(tasks_j, tasks_fj * 1e-15, 1e-15 * (1.0 + static_cast<double>(task_names.size()))) << what;
}

struct TraceResults {
  std::int64_t delivered = 0, lost = 0, correct = 0;
  double latency_sum = 0.0, latency_max = 0.0;
};

// A task's results as the trace recorded them: `kind` for a delivered one, `lost` for a lost one.
TraceResults results_in_trace(const std::vector<json>& trace, const std::string& source, const std::string& kind) {
  TraceResults r;
  for (const auto& record : trace) {
    if (record["source"] != source) continue;
    if (record["kind"] == "lost") ++r.lost;
    if (record["kind"] != kind) continue;
    ++r.delivered;
    const double latency = record["values"][1].get<double>();
    r.latency_sum += latency;
    r.latency_max = std::max(r.latency_max, latency);
    if (kind == "class") r.correct += record["values"][2] == record["values"][3];
  }
  return r;
}

const json& task_named(const json& robot, const std::string& name) {
  for (const auto& t : robot["tasks"])
    if (t["name"] == name) return t;
  throw std::runtime_error("no task " + name);
}

}  // namespace

TEST(TaskAccounting, WhatTasksPaidPlusTheRestIsTheLedgerAtAnyRadioLoss) {
  for (double p : {0.0, 0.2, 0.5}) {
    const RunOutput& run = run_accounting({loss(p)});
    const json& robot = run.report["robots"][0];
    expect_tasks_and_the_rest_make_the_ledger(robot, "loss " + std::to_string(p));
    for (const char* name : {"vo", "classifier", "planner"}) EXPECT_GT(task_named(robot, name)["invocations"].get<int>(), 0) << name;
  }
}

TEST(TaskAccounting, AnEmptyingBatteryCutsTheTasksBillNotTheBalance) {
  // A battery that empties mid-run, with offloads in flight: still exact, and spent = capacity.
  const RunOutput& run = run_accounting({loss(0.2), "/robots/0/battery={\"capacity_j\": 0.02}"});
  const json& robot = run.report["robots"][0];
  ASSERT_FALSE(robot["battery"]["depleted_at_s"].is_null());
  expect_tasks_and_the_rest_make_the_ledger(robot, "depleting");
  EXPECT_EQ(robot["energy"]["total_fj"].get<std::int64_t>(), 20'000'000'000'000);
  EXPECT_EQ(robot["battery"]["remaining_j"].get<double>(), 0.0);
}

TEST(TaskAccounting, LatencyAndLostResultsAreTheDeliveredOnes) {
  const RunOutput& run = run_accounting({loss(0.5)});
  const json& robot = run.report["robots"][0];
  const std::pair<const char*, const char*> tasks[] = {{"vo", "pose"}, {"classifier", "class"}, {"planner", "result"}};
  for (const auto& [name, kind] : tasks) {
    const TraceResults seen = results_in_trace(run.trace, std::string("scout/") + name, kind);
    const json& t = task_named(robot, name);
    EXPECT_EQ(t["delivered"].get<std::int64_t>(), seen.delivered) << name;
    EXPECT_EQ(t["lost"].get<std::int64_t>(), seen.lost) << name;
    EXPECT_LE(seen.delivered + seen.lost, t["invocations"].get<std::int64_t>()) << name;
    ASSERT_GT(seen.delivered, 0) << name;
    EXPECT_NEAR(t["latency_s"]["mean"].get<double>(), seen.latency_sum / static_cast<double>(seen.delivered), 1e-12) << name;
    EXPECT_DOUBLE_EQ(t["latency_s"]["max"].get<double>(), seen.latency_max) << name;
  }
  // At half the packets lost, the offloaded tasks lose results.
  EXPECT_GT(task_named(robot, "classifier")["lost"].get<int>(), 0);
  EXPECT_GT(task_named(robot, "vo")["lost"].get<int>(), 0);
}

TEST(TaskAccounting, ALostClassificationIsCountedNotScored) {
  const RunOutput& run = run_accounting({loss(0.5)});
  const json& c = run.report["robots"][0]["classification"][0];
  const TraceResults seen = results_in_trace(run.trace, "scout/classifier", "class");
  EXPECT_EQ(c["frames_classified"].get<std::int64_t>(), seen.delivered);
  EXPECT_EQ(c["frames_lost"].get<std::int64_t>(), seen.lost);
  EXPECT_EQ(c["correct"].get<std::int64_t>(), seen.correct);
  EXPECT_EQ(c["frames_with_card"], task_named(run.report["robots"][0], "classifier")["invocations"]);
  std::int64_t cells = 0;
  for (const auto& row : c["confusion"])
    for (const auto& v : row) cells += v.get<std::int64_t>();
  EXPECT_EQ(cells, seen.delivered);
  EXPECT_DOUBLE_EQ(c["accuracy"].get<double>(), static_cast<double>(seen.correct) / static_cast<double>(seen.delivered));
}

TEST(TaskAccounting, ALostPoseIsNeverTheEstimate) {
  const RunOutput& run = run_accounting({loss(0.5)});
  const json& n = run.report["robots"][0]["navigation"][0];
  const TraceResults seen = results_in_trace(run.trace, "scout/vo", "pose");
  EXPECT_EQ(n["poses_delivered"].get<std::int64_t>(), seen.delivered);
  EXPECT_EQ(n["poses_lost"].get<std::int64_t>(), seen.lost);
  ASSERT_GT(seen.lost, 0);
  // Each delivered pose is a position of the trace's pose records; a frame whose pose never
  // arrived repeats the estimate before it (the start, for the first frames).
  std::set<std::vector<double>> delivered;
  for (const auto& record : run.trace)
    if (record["source"] == "scout/vo" && record["kind"] == "pose")
      delivered.insert({record["values"][2].get<double>(), record["values"][3].get<double>(), record["values"][4].get<double>()});
  std::ifstream csv(run.out + "/" + n["trajectory_csv"].get<std::string>());
  std::string line;
  std::getline(csv, line);  // header
  std::vector<double> previous = {0.0, 0.0, 0.0};
  std::int64_t rows = 0, repeated = 0;
  while (std::getline(csv, line)) {
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) values.push_back(std::stod(f));
    const std::vector<double> estimate(values.begin() + 5, values.begin() + 8);
    if (estimate == previous) ++repeated;
    else EXPECT_TRUE(delivered.count(estimate)) << "frame " << rows << ": an estimate that was never delivered";
    previous = estimate;
    ++rows;
  }
  EXPECT_EQ(rows, n["frames"].get<std::int64_t>());
  EXPECT_GE(repeated, seen.lost);
}

TEST(TaskAccounting, ClassifierWorkPerInferenceIsTheMeanTheLedgerBooked) {
  const RunOutput& run = run_accounting({"/robots/0/tasks/1/placement=\"onboard\""});
  const json& robot = run.report["robots"][0];
  const json& c = robot["classification"][0];
  const auto inferences = c["frames_with_card"].get<std::int64_t>();
  ASSERT_GT(inferences, 1);
  std::map<std::string, std::int64_t> booked;
  for (const auto& e : robot["energy"]["components"])
    if (e["category"] == "compute" && e["component"] == "classifier") booked[e["unit"].get<std::string>()] = e["count"].get<std::int64_t>();
  EXPECT_DOUBLE_EQ(c["elementwise_ops_per_inference"].get<double>(),
                   static_cast<double>(booked["elementwise_op"]) / static_cast<double>(inferences));
  EXPECT_DOUBLE_EQ(c["macs_per_inference"].get<double>(),
                   static_cast<double>(booked["mac_fp32"] + booked["mac_int8"] + booked["mac_ternary"]) / static_cast<double>(inferences));
}

TEST(TaskAccounting, ABatteryEmptiedByARotorStepGivesExactlyItsCapacity) {
  // A quadrotor hovers on about 8 W: each 1 ms physics step books about 8 mJ of rotor work at
  // once, so the 1 J battery empties inside one such charge.
  const RunOutput run = run_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/quadrotor_hover.json",
                           {"/robots/0/battery={\"capacity_j\": 1}"});
  const json& robot = run.report["robots"][0];
  ASSERT_FALSE(robot["battery"]["depleted_at_s"].is_null());
  EXPECT_EQ(robot["energy"]["total_fj"].get<std::int64_t>(), 1'000'000'000'000'000);
  EXPECT_EQ(robot["battery"]["remaining_j"].get<double>(), 0.0);
  // And the energy over time never goes past it either.
  std::ifstream csv(run.out + "/" + robot["energy_csv"].get<std::string>());
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) EXPECT_GE(std::stod(line.substr(line.rfind(',') + 1)), 0.0) << line;
}
