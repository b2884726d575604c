// Robot kinds driven by the runner: a walker walks and pays for its actuation, a quadrotor
// hovers under PID with its IMU running, and radio loss is reproducible by seed.
#include <gtest/gtest.h>

#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;
using nlohmann::json;

namespace {

json run_example(const std::string& name, const std::vector<std::string>& sets = {}, std::optional<std::uint64_t> seed = {}) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  options.seed = seed;
  const auto config = load_scenario_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/" + name, options);
  RunOptions run;
  run.out_dir = mite::testing::make_temp_dir("robots") + "/out";
  return run_scenario(config, run).report;
}

double component_joules(const json& robot, const std::string& category) {
  return robot["energy"]["by_category"][category].get<double>();
}

}  // namespace

TEST(RobotRuns, AWalkerWalksForwardWithAGaitAndPaysForIt) {
  const json walking = run_example("walker_gait.json");
  const json& robot = walking["robots"][0];
  EXPECT_EQ(robot["kind"], "walker");
  EXPECT_GT(robot["final"]["position_m"][0].get<double>(), 0.05);  // > 5 cm forward in 2 s
  const double actuation = component_joules(robot, "actuation");
  EXPECT_GT(actuation, 0.0);
  int legs_charged = 0;
  for (const auto& c : robot["energy"]["components"])
    if (c["category"] == "actuation" && c["unit"] == "mechanical_fJ") ++legs_charged;
  EXPECT_EQ(legs_charged, 8);  // swing and lift of four legs

  const json standing = run_example("walker_gait.json", {"/robots/0/gait/swing_amplitude_rad=0", "/robots/0/gait/lift_amplitude_rad=0"});
  const json& still = standing["robots"][0];
  EXPECT_LT(std::abs(still["final"]["position_m"][0].get<double>()), 0.005);
  EXPECT_LT(component_joules(still, "actuation"), 0.05 * actuation);
}

TEST(RobotRuns, AQuadrotorHoversUnderPid) {
  const json report = run_example("quadrotor_hover.json");
  const json& robot = report["robots"][0];
  const auto& p = robot["final"]["position_m"];
  // Target (0, 0, 0.5) from a perturbed start: within 2 cm after 5 s.
  EXPECT_NEAR(p[0].get<double>(), 0.0, 0.02);
  EXPECT_NEAR(p[1].get<double>(), 0.0, 0.02);
  EXPECT_NEAR(p[2].get<double>(), 0.5, 0.02);
  EXPECT_GT(component_joules(robot, "actuation"), 0.0);
  // The IMU's constant draw: 8 mW for 5 s.
  EXPECT_NEAR(component_joules(robot, "sensing"), 0.008 * 5.0, 1e-12);
}

TEST(RobotRuns, RadioLossIsReproducibleBySeed) {
  // Enough retries that every message gets through: the lost transmissions only cost more. A
  // battery big enough never to empty, so every invocation pays its whole uplink.
  const std::string big_battery = "/robots/1/battery/capacity_j=1";
  const std::vector<std::string> lossy = {"/robots/1/radio/loss_probability=0.3", "/robots/1/radio/max_retries=100", big_battery};
  const json a = run_example("offload_vs_onboard.json", lossy, 1);
  const json b = run_example("offload_vs_onboard.json", lossy, 1);
  const json c = run_example("offload_vs_onboard.json", lossy, 2);
  const json lossless = run_example("offload_vs_onboard.json", {big_battery}, 1);
  EXPECT_EQ(a["trace_hash"], b["trace_hash"]);
  const double radio_a = component_joules(a["robots"][1], "radio");
  EXPECT_EQ(radio_a, component_joules(b["robots"][1], "radio"));
  EXPECT_NE(a["trace_hash"], c["trace_hash"]);
  // Each packet takes 1 / (1 - 0.3) = 1.43 transmissions on average, and each costs energy.
  const double per_invocation_lossy = radio_a / a["robots"][1]["tasks"][0]["invocations"].get<double>();
  const double per_invocation_clean =
      component_joules(lossless["robots"][1], "radio") / lossless["robots"][1]["tasks"][0]["invocations"].get<double>();
  EXPECT_NEAR(per_invocation_lossy / per_invocation_clean, 1.0 / 0.7, 0.05);
}
