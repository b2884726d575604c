// The closed-loop search (scenarios/examples/explore.json) run end to end: the energy-aware
// return brings the robot home, a battery too small for any return is a reported failure, the
// robot reaches home within a bound set by what it steers on, cards are located where they are,
// offloaded visual odometry steers on late poses, and a sweep of missions is the same at -j 1
// and -j 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;
using nlohmann::json;

namespace {

const std::string kMission = "/robots/0/tasks/2";

struct MissionRunResult {
  json report;
  json mission;               // robots[0].mission[0]
  std::vector<json> answers;  // the classifier's delivered answers (trace "class" records), with trace=true
};

MissionRunResult run_explore(const std::vector<std::string>& sets, bool trace = false) {
  const std::string out = mite::testing::make_temp_dir("mission_run") + "/out";
  std::vector<std::string> args = {MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore.json", "--out", out,
                                   "--quiet"};
  if (trace) args.push_back("--trace");
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_process(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  MissionRunResult run;
  run.report = json::parse(read_text_file(out + "/report.json"));
  run.mission = run.report["robots"][0]["mission"][0];
  if (trace) {
    std::ifstream lines(out + "/trace.jsonl");
    for (std::string line; std::getline(lines, line);)
      if (line.find("\"class\"") != std::string::npos) {
        json record = json::parse(line);
        if (record["kind"] == "class") run.answers.push_back(std::move(record));
      }
  }
  std::filesystem::remove_all(out);
  return run;
}

double distance_to(const json& xyz, const json& xy) {
  return std::hypot(xyz[0].get<double>() - xy[0].get<double>(), xyz[1].get<double>() - xy[1].get<double>());
}

}  // namespace

// 0.12 J cannot pay for the whole search (it takes about 0.22 J): the return rule turns the
// robot home in time, and it arrives with energy left.
TEST(MissionRun, TheBatteryRuleTurnsTheRobotHomeBeforeTheSearchIsDone) {
  const MissionRunResult full = run_explore({kMission + "/state_source=\"truth\""});
  ASSERT_EQ(full.mission["end"], "home");
  EXPECT_NE(full.mission["return"]["reason"], "battery");
  const MissionRunResult low = run_explore({kMission + "/state_source=\"truth\"", "/robots/0/battery/capacity_j=0.12"});
  ASSERT_FALSE(low.mission.is_null());
  EXPECT_EQ(low.mission["return"]["reason"], "battery");
  EXPECT_EQ(low.mission["end"], "home");
  EXPECT_GT(low.mission["battery_left_j"].get<double>(), 0.0);
  EXPECT_LT(low.mission["targets_found"].get<int>(), 2);
  EXPECT_FALSE(low.mission["success"].get<bool>());
  EXPECT_LE(distance_to(low.report["robots"][0]["final"]["position_m"], json{-0.5, -0.5}), 0.15 + 0.01);
}

// Home at the far corner and 0.01 J: no return can make it. The run ends normally, and the
// report says the mission failed by depletion.
TEST(MissionRun, ABatteryTooSmallForAnyReturnEndsAsAReportedFailure) {
  const MissionRunResult r = run_explore({kMission + "/state_source=\"truth\"", kMission + "/home_m=[1.8, 0.9]", "/robots/0/battery/capacity_j=0.01"});
  ASSERT_FALSE(r.mission.is_null());
  EXPECT_FALSE(r.mission["success"].get<bool>());
  EXPECT_EQ(r.mission["end"], "depleted");
  EXPECT_LT(r.mission["mission_time_s"].get<double>(), 5.0);
  EXPECT_NEAR(r.mission["battery_left_j"].get<double>(), 0.0, 1e-9);
}

// Home is the last goal. With the truth as feedback the robot stops within the home tolerance
// (0.15 m) of it; with its estimate, within the tolerance plus the largest error visual
// odometry made in the run (what it steered on can be that far off).
TEST(MissionRun, TheRobotGetsHomeWithinItsToleranceAndItsEstimatesError) {
  const MissionRunResult truth = run_explore({kMission + "/state_source=\"truth\""});
  ASSERT_EQ(truth.mission["end"], "home");
  EXPECT_LE(distance_to(truth.report["robots"][0]["final"]["position_m"], json{-0.5, -0.5}), 0.15 + 0.01);
  const MissionRunResult estimate = run_explore({});
  ASSERT_EQ(estimate.mission["end"], "home");
  const double vo_max_error = estimate.report["robots"][0]["navigation"][0]["errors"]["max_m"].get<double>();
  EXPECT_GT(vo_max_error, 0.0);
  const double miss = distance_to(estimate.report["robots"][0]["final"]["position_m"], json{-0.5, -0.5});
  EXPECT_LE(miss, 0.15 + vo_max_error);
  EXPECT_NEAR(miss, estimate.mission["final_localisation_error_m"].get<double>(), 0.15 + 0.01);
}

// Without camera noise and with the true pose, every confirmed card (whatever class the
// classifier gave it) is located within 0.4 m of a card of the arena: its distance is
// fx x width / box width, and at 1 m a 0.2 m card is 16 pixels wide, so one pixel of box is 6 %
// of the distance; the sightings merged into it were taken from up to 1 m away.
TEST(MissionRun, AFoundCardIsWithinPointFourMetresOfATrueOneAtSigmaZero) {
  const MissionRunResult r = run_explore({kMission + "/state_source=\"truth\"", "/robots/0/camera/noise/gaussian_sigma=0"});
  ASSERT_GE(r.mission["finds"].size(), 1u);
  const json scenario = json::parse(read_text_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore.json"));
  for (const auto& find : r.mission["finds"]) {
    double nearest = 1e9;
    for (const auto& card : scenario["world"]["cards"]) nearest = std::min(nearest, distance_to(card["position_m"], find["position_m"]));
    EXPECT_LE(nearest, 0.4) << find.dump();
    if (find["correct"].get<bool>()) {
      EXPECT_LE(find["error_m"].get<double>(), 0.4) << find.dump();
    }
  }
}

// Offloaded at the paper's 1 Mbit/s, a 160 x 160 frame takes 0.2 s of air time and the poses
// arrive seconds late: the robot steers on IMU propagation between them, and the bill shows the
// radio: the mission costs more than twice as much. (Its time on one seed goes either way; the
// experiment mission_placement.json measures it over seeds, docs/RESULTS.md.)
TEST(MissionRun, OffloadedVisualOdometrySteersOnLatePosesAndCostsTheMission) {
  const MissionRunResult onboard = run_explore({kMission + "/state_source=\"estimate\""});
  const MissionRunResult offload = run_explore({"/robots/0/tasks/0/placement=\"offload\""});
  ASSERT_FALSE(onboard.mission.is_null());
  ASSERT_FALSE(offload.mission.is_null());
  const json& vo_off = offload.report["robots"][0]["tasks"][0];
  EXPECT_EQ(vo_off["name"], "vo");
  EXPECT_GT(vo_off["latency_s"]["mean"].get<double>(), 1.3);
  EXPECT_LT(onboard.report["robots"][0]["tasks"][0]["latency_s"]["mean"].get<double>(), 0.1);
  EXPECT_GT(offload.mission["energy_j"]["total"].get<double>(), 2.0 * onboard.mission["energy_j"]["total"].get<double>());
  EXPECT_GT(offload.mission["energy_j"]["by_category"]["radio"].get<double>(), 0.0);
}

// With inspect_m the robot goes to look at what it glimpsed: the classifier gets more answers a
// second on the cards, and the search is done sooner (with the truth as state source, so the
// path changes only by the inspections; seed 9: 195 answers in 49.3 s without, 192 in 34.0 s
// with).
TEST(MissionRun, InspectingASightingGivesTheClassifierMoreViewsOfTheCards) {
  const auto answers_per_s = [](const MissionRunResult& r) {
    return static_cast<double>(r.report["robots"][0]["classification"][0]["frames_classified"].get<std::int64_t>()) /
           r.mission["mission_time_s"].get<double>();
  };
  const MissionRunResult passing = run_explore({kMission + "/state_source=\"truth\"", kMission + "/inspect_m=0"});
  const MissionRunResult looking = run_explore({kMission + "/state_source=\"truth\""});  // explore.json looks from 0.45 m
  ASSERT_FALSE(passing.mission.is_null());
  ASSERT_FALSE(looking.mission.is_null());
  EXPECT_GT(answers_per_s(looking), 1.2 * answers_per_s(passing));
  EXPECT_LT(looking.mission["mission_time_s"].get<double>(), passing.mission["mission_time_s"].get<double>());
  EXPECT_EQ(looking.mission["end"], "home");
}

// The shipped search succeeds on its own seed (9), on the robot's estimate and on the truth: both
// targets ("Ankle boot", "Dress": the classes the shipped classifier names from the oblique,
// 16-pixel views, docs/RESULTS.md) found where their cards are, no false find, home. Each find
// comes after the classifier delivered frames_to_confirm (4) answers of that class for that card:
// a find is earned from what the robot saw, never before it saw it.
TEST(MissionRun, TheShippedSearchFindsBothTargetsAfterSeeingThem) {
  for (const char* source : {"estimate", "truth"}) {
    SCOPED_TRACE(source);
    const MissionRunResult r = run_explore({kMission + "/state_source=\"" + std::string(source) + "\""}, true);
    ASSERT_FALSE(r.mission.is_null());
    EXPECT_TRUE(r.mission["success"].get<bool>()) << r.mission["finds"].dump();
    EXPECT_EQ(r.mission["end"], "home");
    EXPECT_EQ(r.mission["targets_found"], 2);
    EXPECT_EQ(r.mission["false_finds"], 0);
    const json& classes = r.report["robots"][0]["classification"][0]["classes"];
    ASSERT_EQ(r.mission["targets"].size(), 2u);
    for (const auto& target : r.mission["targets"]) {
      ASSERT_TRUE(target["found"].get<bool>()) << target.dump();
      const auto label = static_cast<double>(std::find(classes.begin(), classes.end(), target["class"]) - classes.begin());
      const double found_at = target["time_to_find_s"].get<double>();
      double first_seen = -1.0;
      int before_find = 0;  // answers of the target's class for a card of that class, delivered by the find
      for (const auto& a : r.answers)
        if (a["values"][2].get<double>() == label && a["values"][3].get<double>() == label) {
          const double at = a["t_ns"].get<double>() * 1e-9;
          if (first_seen < 0) first_seen = at;
          if (at <= found_at + 1e-9) ++before_find;
        }
      EXPECT_GE(first_seen, 0.0) << target.dump();
      EXPECT_GT(found_at, first_seen) << target.dump();
      EXPECT_GE(before_find, 4) << target.dump();
    }
  }
}

// VO scaled by the floor at the camera's known height (scale_source "ground_plane"): the closed
// loop has no oracle input left, and the search succeeds on its estimate (seed 4; 7 of seeds
// 1-10, docs/RESULTS.md "VO's scale from the floor").
TEST(MissionRun, ScaledByTheFloorTheSearchSucceedsOnItsEstimate) {
  const std::string vo = "/robots/0/tasks/0";
  const MissionRunResult r = run_explore({"/seed=4", "/duration_s=60", vo + "/scale_source=\"ground_plane\""});
  ASSERT_FALSE(r.mission.is_null());
  EXPECT_EQ(r.mission["state_source"], "estimate");
  EXPECT_TRUE(r.mission["success"].get<bool>()) << r.mission["finds"].dump();
  EXPECT_EQ(r.mission["end"], "home");
  EXPECT_EQ(r.mission["false_finds"], 0);
  EXPECT_LT(r.mission["final_localisation_error_m"].get<double>(), 0.3);
  const json& nav = r.report["robots"][0]["navigation"][0];
  EXPECT_EQ(nav["scale_source"], "ground_plane");
  EXPECT_GE(nav["ground_plane"]["fits_with_floor"].get<double>(), 0.8 * nav["ground_plane"]["fits"].get<double>());
}

// The camera's height is really what scales the motion: believing it 1.5 times higher than it is
// (0.09 m for the rig's 0.06 m) makes the robot think it went about 1.5 times as far.
TEST(MissionRun, AFloorScaleFromAWrongCameraHeightMisjudgesTheDistance) {
  const std::string vo = "/robots/0/tasks/0";
  const auto ratio = [&](const std::string& height) {
    std::vector<std::string> sets = {"/seed=4", "/duration_s=10", vo + "/scale_source=\"ground_plane\""};
    if (!height.empty()) sets.push_back(vo + "/ground_plane/camera_height_m=" + height);
    const MissionRunResult r = run_explore(sets);
    return r.mission.is_null() ? 0.0 : r.mission["estimated_distance_m"].get<double>() / r.mission["distance_m"].get<double>();
  };
  const double right = ratio(""), wrong = ratio("0.09");
  EXPECT_NEAR(right, 1.0, 0.1);
  EXPECT_NEAR(wrong, 1.5, 0.15);
}

// A sweep of missions (placement x seed) gives the same results at -j 1 and -j 2.
TEST(MissionRun, ASweepOfMissionsIsTheSameAtOneAndTwoJobs) {
  const std::string dir = mite::testing::make_temp_dir("mission_sweep");
  const json sweep = {{"name", "mission_jobs"},
                      {"scenario", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore.json"},
                      {"axes", {{{"pointer", "/robots/0/tasks/0/placement"}, {"values", {"onboard", "offload"}}},
                                {{"pointer", "/duration_s"}, {"values", {8}}}}},
                      {"seeds", {1, 2}},
                      {"metrics", {"/robots/0/mission/0/mission_time_s", "/robots/0/mission/0/coverage", "/robots/0/energy/total_j"}}};
  std::ofstream(dir + "/sweep.json") << sweep.dump(2);
  std::vector<std::string> results;
  for (const char* jobs : {"1", "2"}) {
    const auto r = run_process({MITE_BINARY, "sweep", dir + "/sweep.json", "--out", dir + "/out" + jobs, "-j", jobs, "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    std::string text = read_text_file(dir + "/out" + std::string(jobs) + "/results.jsonl");
    std::vector<std::string> lines;
    for (std::size_t at = 0, next; at < text.size(); at = next + 1) {
      next = text.find('\n', at);
      if (next == std::string::npos) next = text.size();
      json line = json::parse(text.substr(at, next - at));
      line.erase("wall_time_s");
      lines.push_back(line.dump());
    }
    std::sort(lines.begin(), lines.end());
    ASSERT_EQ(lines.size(), 4u);
    std::string joined;
    for (const auto& l : lines) joined += l + "\n";
    results.push_back(joined);
  }
  EXPECT_EQ(results[0], results[1]);
}
