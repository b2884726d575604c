// The energy model through the whole runner: the paper's arithmetic, exact depletion, ledger
// conservation and the on-board/offload comparison of scenarios/examples/offload_vs_onboard.json.
#include <gtest/gtest.h>

#include <filesystem>

#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;
using nlohmann::json;

namespace {

json run_example(const std::string& name, const LoadOptions& options = {}) {
  const auto config = load_scenario_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/" + name, options);
  RunOptions run;
  run.out_dir = mite::testing::make_temp_dir("energy") + "/out";
  const auto result = run_scenario(config, run);
  EXPECT_TRUE(std::filesystem::exists(run.out_dir + "/report.json"));
  return result.report;
}

const json& robot_named(const json& report, const std::string& name) {
  for (const auto& r : report["robots"])
    if (r["name"] == name) return r;
  throw std::runtime_error("no robot " + name);
}

}  // namespace

TEST(EnergyRun, OffloadingAFramePaysThePapersPrice) {
  const json report = run_example("offload_vs_onboard.json");
  const json& offload = robot_named(report, "offload");
  const json& task = offload["tasks"][0];
  const auto invocations = task["invocations"].get<int>();
  ASSERT_GT(invocations, 0);
  // One 128x128 8-bit frame at 1 nJ/bit with x10 overhead: exactly 1.31072 mJ per invocation,
  // but the last uplink emptied the 10 mJ battery and got only what was left.
  std::int64_t tx_fj = 0, rx_fj = 0;
  for (const auto& c : offload["energy"]["components"]) {
    if (c["component"] == "tx") tx_fj = c["femtojoules"].get<std::int64_t>();
    if (c["component"] == "rx") rx_fj = c["femtojoules"].get<std::int64_t>();
  }
  EXPECT_GT(tx_fj, (invocations - 1) * 1'310'720'000'000);
  EXPECT_LT(tx_fj, invocations * 1'310'720'000'000);
  EXPECT_EQ(tx_fj + rx_fj, 10'000'000'000'000);
  // The 131,072-bit frame x10 takes 1.31072 s on a 1 Mbit/s link; with the remote compute
  // (782,368 MACs at 1e11 MAC/s) and 80 bits down, the latency is just above it.
  EXPECT_NEAR(task["latency_s"]["mean"].get<double>(), 1.31072 + 782368 / 1e11 + 80 / 1e6, 2e-9);
  // What on board would have cost: 782,368 MACs at 1 pJ/MAC = 0.782368 uJ per invocation.
  EXPECT_NEAR(task["energy_j"]["onboard"].get<double>(), invocations * 0.782368e-6, 1e-18);
}

TEST(EnergyRun, TheOffloadingRobotDepletesAtTheExactInstantAndStops) {
  const json report = run_example("offload_vs_onboard.json");
  const json& offload = robot_named(report, "offload");
  const json& onboard = robot_named(report, "onboard");
  // 0.01 J / 1.31072 mJ = 7.6: the eighth uplink, charged at t = 14 s, empties the battery.
  EXPECT_DOUBLE_EQ(offload["battery"]["depleted_at_s"].get<double>(), 14.0);
  EXPECT_EQ(offload["tasks"][0]["invocations"], 8);  // nothing after depletion
  EXPECT_TRUE(onboard["battery"]["depleted_at_s"].is_null());
  EXPECT_EQ(onboard["tasks"][0]["invocations"], 11);  // t = 0, 2, ..., 20 (events at the end time run)
  EXPECT_LT(onboard["energy"]["total_j"].get<double>(), offload["energy"]["total_j"].get<double>());
}

TEST(EnergyRun, CategoryTotalsAreTheSumsOfTheirComponents) {
  const json report = run_example("offload_vs_onboard.json");
  for (const auto& robot : report["robots"]) {
    double sum = 0.0;
    for (const auto& c : robot["energy"]["components"]) sum += c["joules"].get<double>();
    double by_category = 0.0;
    for (const auto& [name, j] : robot["energy"]["by_category"].items()) by_category += j.get<double>();
    const double total = robot["energy"]["total_j"].get<double>();
    EXPECT_NEAR(sum, total, 1e-15 * (1 + total));
    EXPECT_NEAR(by_category, total, 1e-15 * (1 + total));
    // The battery lost exactly what the ledger booked; the one that emptied (from an uplink
    // charge) gave exactly its capacity.
    EXPECT_NEAR(robot["battery"]["capacity_j"].get<double>() - robot["battery"]["remaining_j"].get<double>(), total, 1e-15);
    if (!robot["battery"]["depleted_at_s"].is_null()) {
      EXPECT_EQ(robot["energy"]["total_fj"].get<std::int64_t>(), 10'000'000'000'000) << robot["name"];
      EXPECT_EQ(robot["battery"]["remaining_j"].get<double>(), 0.0) << robot["name"];
    }
  }
}

TEST(EnergyRun, AConstantIdleDrawEmptiesTheBatteryAtTheAnalyticTime) {
  LoadOptions o;
  // 1 mJ at 3 mW: empty after 1/3 s = 333,333,334 ns (rounded up to the first whole ns).
  o.overrides.push_back(parse_override("/robots/0/prices={\"idle_power_w\": 0.003}"));
  o.overrides.push_back(parse_override("/robots/0/battery/capacity_j=0.001"));
  o.overrides.push_back(parse_override("/robots/0/tasks=[]"));
  const json report = run_example("offload_vs_onboard.json", o);
  const json& robot = robot_named(report, "onboard");
  EXPECT_DOUBLE_EQ(robot["battery"]["depleted_at_s"].get<double>(), 0.333333334);
  // 3 mW x 333,333,334 ns would be 2 fJ more than the battery held: the draw got what was left.
  EXPECT_EQ(robot["energy"]["total_fj"].get<std::int64_t>(), 1'000'000'000'000);
  EXPECT_EQ(robot["energy"]["by_category"]["idle"].get<double>(), 0.001);
  EXPECT_EQ(robot["battery"]["remaining_j"].get<double>(), 0.0);
}

TEST(EnergyRun, InvalidPricesCapacitiesAndRatesAreRefusedWithTheirPath) {
  const std::string file = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/offload_vs_onboard.json";
  const std::pair<const char*, const char*> cases[] = {
      {"/robots/0/prices/mac_fp32_pj=-1", "/robots/0/prices/mac_fp32_pj: expected a number >= 0, got -1"},
      {"/robots/0/prices/networking_overhead=0.5", "/robots/0/prices/networking_overhead: expected a number in [1, 1000000], got 0.5"},
      {"/robots/0/battery/capacity_j=0", "/robots/0/battery/capacity_j: expected a number in [1e-15, 9000], got 0"},
      // One rule for the capacity, in the reader and in energy/: no second message for a value
      // the reader let through.
      {"/robots/0/battery/capacity_j=1e-16", "/robots/0/battery/capacity_j: expected a number in [1e-15, 9000], got 1e-16"},
      {"/robots/0/battery/capacity_j=9000.5", "/robots/0/battery/capacity_j: expected a number in [1e-15, 9000], got 9000.5"},
      {"/robots/1/radio={\"bitrate_bps\": 0}", "/robots/1/radio/bitrate_bps: expected a number in [1, 1e+12], got 0"},
      {"/robots/0/processor={\"macs_per_second\": -5}", "/robots/0/processor/macs_per_second: expected a number in (0, 1e+18], got -5"},
      {"/robots/0/tasks/0/placement=\"remote\"", "/robots/0/tasks/0/placement: expected one of \"onboard\", \"offload\", \"adaptive\", got \"remote\""},
      {"/robots/0/tasks/0/period_s=0", "/robots/0/tasks/0/period_s: expected a number in (1e-06, 1000000], got 0"},
      {"/base_station/processor={\"macs_per_second\": 0}", "/base_station/processor/macs_per_second: expected a number in (0, 1e+18], got 0"},
  };
  for (const auto& [set, expected] : cases) {
    const auto r = mite::testing::run_process({MITE_BINARY, "validate", file, "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find(expected), std::string::npos) << set << "\n" << r.err;
  }
}
