// The quadrotor's closed-loop search (scenarios/examples/explore_quadrotor_mission.json) flown on
// its own estimate with the altimeter on, end to end on seed 6: the estimator takes
// VO's poses as displacements (the gyroscope keeps the attitude), and the flight stays at its
// height, off the floor, and ends with a bounded localisation error. With VO's absolute poses
// (their drifted attitude tilts the propagated thrust) the same flight diverges.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;
using nlohmann::json;

namespace {

struct QuadrotorRun {
  json mission;  // robots[0].mission[0]
  double min_height_m = std::numeric_limits<double>::infinity();
  double max_height_m = -std::numeric_limits<double>::infinity();
  int states = 0;
};

// The true heights come from the trace's "state" records (position first), one per 10 ms.
QuadrotorRun fly(const std::vector<std::string>& sets) {
  const std::string out = mite::testing::make_temp_dir("mission_quadrotor") + "/out";
  std::vector<std::string> args = {MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore_quadrotor_mission.json",
                                   "--out", out, "--quiet", "--trace", "--seed", "6"};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_process(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  QuadrotorRun run;
  if (r.exit_code != 0) return run;
  run.mission = json::parse(read_text_file(out + "/report.json"))["robots"][0]["mission"][0];
  std::istringstream trace(read_text_file(out + "/trace.jsonl"));
  for (std::string line; std::getline(trace, line);) {
    const json record = json::parse(line);
    if (record["kind"] != "state" || record["source"] != "scout") continue;
    const double z = record["values"][2].get<double>();
    run.min_height_m = std::min(run.min_height_m, z);
    run.max_height_m = std::max(run.max_height_m, z);
    ++run.states;
  }
  std::filesystem::remove_all(out);
  return run;
}

}  // namespace

// Seed 6, 60 s (one of the 3 seeds in 1-10 whose flown search succeeds on its estimate,
// docs/MISSION.md "The quadrotor's search"): the flight holds 0.4 m within 0.1 m the whole way
// (measured 0.396-0.404 m; no contact with the floor, which it would need 0.4 m of height error
// to reach), and the feedback ends within 0.5 m of the truth, at home (measured: 0.16 m). With
// absolute poses the estimate runs away (measured: 25 km). Seed 5 also succeeds but climbs to
// 0.82 m once, when the altimeter reads an obstacle's top as the floor (docs/MISSION.md).
TEST(MissionQuadrotor, OnItsEstimateWithTheAltimeterTheQuadrotorHoldsItsHeightAndKnowsWhereItIs) {
  const QuadrotorRun displaced = fly({});
  ASSERT_FALSE(displaced.mission.is_null());
  EXPECT_GT(displaced.states, 2000);
  EXPECT_GT(displaced.min_height_m, 0.3);
  EXPECT_LT(displaced.max_height_m, 0.5);
  EXPECT_LT(displaced.mission["final_localisation_error_m"].get<double>(), 0.5);
  EXPECT_EQ(displaced.mission["end"], "home");

  const QuadrotorRun absolute = fly({"/robots/0/tasks/2/estimator/poses=\"absolute\""});
  ASSERT_FALSE(absolute.mission.is_null());
  EXPECT_GT(absolute.mission["final_localisation_error_m"].get<double>(), 10.0);
}
