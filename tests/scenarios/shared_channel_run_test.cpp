// The base station's shared channel through the whole runner (/base_station/channel/shared):
// transfers queue first come first served, the waits join the latency, the adaptive rule sees
// the backlog, and explore_swarm's offloading robot is slower among ten than alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;
using nlohmann::json;

namespace {

json run_text(const std::string& text, const std::vector<Override>& overrides = {}) {
  LoadOptions o;
  o.overrides = overrides;
  const auto config = load_scenario_text(text, "shared_channel", o);
  RunOptions run;
  run.out_dir = mite::testing::make_temp_dir("channel") + "/out";
  return run_scenario(config, run).report;
}

json run_file(const std::string& path, const std::vector<Override>& overrides = {}) {
  LoadOptions o;
  o.overrides = overrides;
  const auto config = load_scenario_file(path, o);
  RunOptions run;
  run.out_dir = mite::testing::make_temp_dir("channel") + "/out";
  return run_scenario(config, run).report;
}

const json& task_of(const json& report, std::size_t robot, const std::string& task) {
  for (const auto& t : report["robots"][robot]["tasks"])
    if (t["name"] == task) return t;
  throw std::runtime_error("no task " + task);
}

// Two robots offload one 128x128 frame each at t = 0 (and never again in the run); a third, if
// asked, decides adaptively at 0.1 s with a 0.5 s deadline.
std::string two_offloaders(bool shared, bool with_adaptive) {
  const std::string robot = R"({"kind": "body", "mass_kg": 0.001, "shape": {"kind": "box", "size_m": [0.01, 0.01, 0.005]},
      "tasks": [{"name": "up", "kind": "workload", "period_s": 100, "macs": 782368, "input_bits": 131072, "output_bits": 8,
                 "placement": "offload"}]})";
  std::string text = R"({"duration_s": 5, "robots": [)";
  text.append(R"({"name": "a", "position_m": [0, 0, 0.0025], )").append(robot.substr(1));
  text.append(R"(, {"name": "b", "position_m": [0.05, 0, 0.0025], )").append(robot.substr(1));
  if (with_adaptive)
    text.append(R"(, {"name": "c", "position_m": [0.1, 0, 0.0025], "kind": "body", "mass_kg": 0.001, "shape": {"kind": "box", "size_m": [0.01, 0.01, 0.005]},
      "tasks": [{"name": "up", "kind": "workload", "period_s": 100, "phase_s": 0.1, "macs": 782368, "input_bits": 8000,
                 "output_bits": 8, "placement": "adaptive", "adaptive": {"deadline_s": 0.5}}]})");
  text.append(R"(], "base_station": {"channel": {"shared": )").append(shared ? "true" : "false").append("}}}");
  return text;
}

constexpr double kFrameAir = 1.31072;        // 131,072 bits x10 at 1 Mbit/s
constexpr double kCompute = 782368 / 1e11;   // on the base station
constexpr double kReplyAir = 80e-6;          // 8 bits x10

}  // namespace

TEST(SharedChannelRun, PrivateLinksNeverWait) {
  const json report = run_text(two_offloaders(false, false));
  EXPECT_TRUE(report["base_station"]["channel"].is_null());
  for (std::size_t r : {0u, 1u}) {
    const json& t = task_of(report, r, "up");
    EXPECT_EQ(t["queue_wait_s"]["max"].get<double>(), 0.0);
    EXPECT_NEAR(t["latency_s"]["mean"].get<double>(), kFrameAir + kCompute + kReplyAir, 1e-9);
  }
}

TEST(SharedChannelRun, TransfersQueueFirstComeFirstServed) {
  const json report = run_text(two_offloaders(true, false));
  // a's uplink goes first (a is listed first, both ask at t = 0); b's uplink waits for it.
  // a's reply is asked for after b's uplink, so it waits for b's frame to finish; b's reply
  // waits for a's 80 us reply, less b's own compute time.
  const double a_wait = 2 * kFrameAir - (kFrameAir + kCompute);
  const double b_wait = kFrameAir + (kReplyAir - kCompute);
  const json& a = task_of(report, 0, "up");
  const json& b = task_of(report, 1, "up");
  EXPECT_NEAR(a["queue_wait_s"]["max"].get<double>(), a_wait, 1e-9);
  EXPECT_NEAR(b["queue_wait_s"]["max"].get<double>(), b_wait, 1e-9);
  EXPECT_NEAR(a["latency_s"]["mean"].get<double>(), kFrameAir + kCompute + kReplyAir + a_wait, 1e-9);
  EXPECT_NEAR(b["latency_s"]["mean"].get<double>(), kFrameAir + kCompute + kReplyAir + b_wait, 1e-9);
  const json& channel = report["base_station"]["channel"];
  EXPECT_EQ(channel["transfers"], 4);  // two uplinks, two replies
  EXPECT_NEAR(channel["busy_s"].get<double>(), 2 * (kFrameAir + kReplyAir), 1e-9);
  EXPECT_NEAR(channel["utilisation"].get<double>(), 2 * (kFrameAir + kReplyAir) / 5.0, 1e-9);
  // Per transfer: a's uplink 0, b's uplink a whole frame, then the two replies' waits.
  EXPECT_NEAR(channel["queue_wait_s"]["max"].get<double>(), kFrameAir, 1e-9);
  EXPECT_NEAR(channel["queue_wait_s"]["mean"].get<double>(), (kFrameAir + a_wait + (kReplyAir - kCompute)) / 4, 1e-9);
  // Energy is what a private link costs: the same bits at the same prices.
  const json private_links = run_text(two_offloaders(false, false));
  for (std::size_t r : {0u, 1u})
    EXPECT_EQ(report["robots"][r]["energy"]["total_j"], private_links["robots"][r]["energy"]["total_j"]);
}

TEST(SharedChannelRun, RetransmissionsHoldTheChannelToo) {
  // 10 % of packets lost (up to 3 retries each): every bit each radio sent or received, first
  // tries and retries, held the channel for 10 bits on the air at 1 Mbit/s.
  const Override lossy_a{"/robots/0/radio", json{{"loss_probability", 0.1}}};
  const Override lossy_b{"/robots/1/radio", json{{"loss_probability", 0.1}}};
  const json report = run_text(two_offloaders(true, false), {lossy_a, lossy_b});
  std::int64_t bits = 0;
  for (const auto& robot : report["robots"])
    for (const auto& c : robot["energy"]["components"])
      if (c["category"] == "radio") bits += c["count"].get<std::int64_t>();
  EXPECT_GT(bits, 2 * (131072 + 8));  // some packets were sent again
  EXPECT_NEAR(report["base_station"]["channel"]["busy_s"].get<double>(), static_cast<double>(bits) * 10 / 1e6, 1e-9);
  EXPECT_GT(report["base_station"]["channel"]["busy_s"].get<double>(), 2 * (kFrameAir + kReplyAir));
}

TEST(SharedChannelRun, TheAdaptiveRuleSeesTheBacklog) {
  // At 0.1 s the shared channel still holds 2.5 s of frames: c's 80 ms upload would miss its
  // 0.5 s deadline, so c computes on board; on a private link it offloads.
  const json shared = run_text(two_offloaders(true, true));
  const json priv = run_text(two_offloaders(false, true));
  EXPECT_EQ(task_of(priv, 2, "up")["offloaded"], 1);
  EXPECT_EQ(task_of(shared, 2, "up")["offloaded"], 0);
  EXPECT_EQ(task_of(shared, 2, "up")["invocations"], 1);
}

TEST(SharedChannelRun, RunsRepeatBitForBit) {
  const json first = run_text(two_offloaders(true, true));
  const json second = run_text(two_offloaders(true, true));
  EXPECT_EQ(first["trace_hash"], second["trace_hash"]);
  EXPECT_NE(first["trace_hash"], run_text(two_offloaders(false, true))["trace_hash"]);  // the waits are in the trace
}

TEST(SharedChannelRun, TheSummaryAndTheHtmlReportSayHowBusyTheChannelWas) {
  const std::string dir = mite::testing::make_temp_dir("channel");
  for (const bool shared : {true, false}) {
    const std::string scenario = dir + (shared ? "/shared.json" : "/private.json");
    std::ofstream(scenario) << two_offloaders(shared, false);
    const auto r = mite::testing::run_process({MITE_BINARY, "run", scenario, "--out", dir + (shared ? "/out_shared" : "/out_private")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("channel    shared: 4 transfers, busy 2.622 s (52.4 % of the run)") != std::string::npos, shared) << r.out;
    EXPECT_EQ(r.out.find("(queued 1.311 s)") != std::string::npos, shared) << r.out;
    const std::string html = mite::testing::read_text_file(dir + (shared ? "/out_shared" : "/out_private") + "/report.html");
    EXPECT_EQ(html.find("<td>shared channel</td><td>4 transfers, busy 2.6216 s (52.4 % of the run)") != std::string::npos, shared);
  }
}

// explore_swarm: ten robots offload their classifier crops over one shared channel. Robot 0's
// mean offload latency is higher among the ten than alone; alone it is the private-link one.
TEST(SharedChannelRun, InTheSwarmOffloadingIsSlowerThanAlone) {
  const std::string swarm = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore_swarm.json";
  const json doc = json::parse(mite::testing::read_text_file(swarm));
  ASSERT_EQ(doc["robots"].size(), 10u);
  ASSERT_TRUE(doc["base_station"]["channel"]["shared"].get<bool>());
  const Override alone{"/robots", json::array({doc["robots"][0]})};
  const Override private_links{"/base_station/channel/shared", false};

  const json ten = run_file(swarm);
  const json ten_private = run_file(swarm, {private_links});
  const json one = run_file(swarm, {alone});
  const json one_private = run_file(swarm, {alone, private_links});

  const json& in_swarm = task_of(ten, 0, "classifier");
  const json& by_itself = task_of(one, 0, "classifier");
  ASSERT_GT(by_itself["offloaded"].get<int>(), 0);
  ASSERT_EQ(in_swarm["offloaded"], in_swarm["invocations"]);
  EXPECT_GT(in_swarm["latency_s"]["mean"].get<double>(), by_itself["latency_s"]["mean"].get<double>());
  EXPECT_GT(in_swarm["queue_wait_s"]["mean"].get<double>(), 0.0);
  EXPECT_GT(ten["base_station"]["channel"]["utilisation"].get<double>(), 0.0);
  // Alone, nothing queues: exactly the private link.
  EXPECT_EQ(by_itself["queue_wait_s"]["max"].get<double>(), 0.0);
  EXPECT_EQ(by_itself["latency_s"], task_of(one_private, 0, "classifier")["latency_s"]);
  // In the swarm the queue holds the results back: fewer reach the robot before the end, and
  // each of those came later than any on a private link.
  const json& in_swarm_private = task_of(ten_private, 0, "classifier");
  ASSERT_EQ(in_swarm_private["invocations"], in_swarm["invocations"]);
  EXPECT_EQ(in_swarm_private["delivered"], in_swarm_private["invocations"]);
  EXPECT_LT(in_swarm["delivered"].get<int>(), in_swarm_private["delivered"].get<int>());
  EXPECT_GT(in_swarm["latency_s"]["mean"].get<double>(), in_swarm_private["latency_s"]["max"].get<double>());
}
