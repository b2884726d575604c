// A sweep's runs can be `mite learn` as well as `mite run` (the sweep file's /command), so the
// paper's experiments are each one sweep file; every such file in scenarios/experiments is valid.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "scenarios/kitti_vo/kitti_vo_commands.hpp"
#include "scenarios/learn/learn_commands.hpp"
#include "scenarios/run/runner.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/sweep/sweep_spec.hpp"
#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kLearnScenario = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/learn/walker_mbrl.json";

std::string write_sweep(const std::string& dir, const json& sweep) {
  const std::string path = dir + "/sweep.json";
  std::ofstream(path) << sweep.dump(2);
  return path;
}

// A `mite vo` experiment reads a sequence rendered first (docs/RESULTS.md gives the command); here
// its config is validated, with every cell's overrides, on a small sequence exported now.
scenarios::SweepableCommand vo_command_on_a_small_sequence() {
  scenarios::LoadOptions options;
  for (const char* set : {"/duration_s=0.2", "/outputs/kitti=true"}) options.overrides.push_back(scenarios::parse_override(set));
  scenarios::RunOptions run;
  run.out_dir = make_temp_dir("experiment_vo_sequence") + "/out";
  scenarios::run_scenario(
      scenarios::load_scenario_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/visual_odometry.json", options), run);
  scenarios::SweepableCommand vo = scenarios::kitti_vo_command_for_sweeps();
  const auto load = vo.load;
  const std::string kitti = run.out_dir + "/kitti/rig";
  vo.load = [load, kitti](const std::string& path, std::vector<scenarios::Override> overrides) {
    overrides.push_back({"/sequence", kitti + "/sequences/00"});
    overrides.push_back({"/poses", kitti + "/poses/00.txt"});
    return load(path, overrides);
  };
  return vo;
}

TEST(ExperimentSweeps, EveryExperimentSweepFileIsValid) {
  const std::vector<scenarios::SweepableCommand> commands = {
      scenarios::run_command_for_sweeps(), scenarios::learn_command_for_sweeps(), vo_command_on_a_small_sequence()};
  std::size_t sweeps = 0;
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(std::string(MITE_SOURCE_DIR) + "/scenarios/experiments")) {
    if (entry.path().extension() != ".json") continue;
    const json doc = json::parse(read_text_file(entry.path().string()));
    if (!doc.contains("axes")) continue;  // a scenario, learn scenario or study of its own
    ++sweeps;
    names.insert(entry.path().stem().string());
    try {
      const auto spec = scenarios::read_sweep_file(entry.path().string(), commands);
      EXPECT_FALSE(spec.metrics.empty()) << entry.path();
    } catch (const scenarios::InputError& e) {
      ADD_FAILURE() << entry.path() << ": " << e.problems().front();
    }
  }
  EXPECT_GE(sweeps, 3u) << "classification, energy and locomotion at least";
  // Navigation (docs/RESULTS.md): the medium trajectory's sweeps and the easy and hard ones'.
  for (const char* name : {"nav_static_noise", "nav_static_noise_redetect", "nav_dynamic_noise", "nav_detectors", "nav_dt_range",
                           "nav_slipd_static_noise", "nav_easy_static_noise", "nav_easy_dynamic_noise", "nav_hard_static_noise",
                           "nav_hard_dynamic_noise", "kitti_scale_static_noise", "kitti_scale_dynamic_noise", "kitti_scale_easy_static_noise",
                           "kitti_scale_easy_dynamic_noise", "kitti_scale_hard_static_noise", "kitti_scale_hard_dynamic_noise"}) {
    EXPECT_TRUE(names.contains(name)) << name << ".json: not among the experiment sweep files validated here";
  }
}

TEST(LearnSweep, RunsMiteLearnAndCollectsItsReport) {
  const std::string dir = make_temp_dir("learn_sweep");
  const std::string sweep = write_sweep(dir, {{"command", "learn"},
                                              {"scenario", kLearnScenario},
                                              {"axes", {{{"pointer", "/learn/method"}, {"values", {"random_search"}}},
                                                        {{"pointer", "/learn/iterations"}, {"values", {2}}}}},
                                              {"seeds", {1, 2}},
                                              {"metrics", {"/best/forward_distance_m", "/method"}}});
  const auto r = run_process({MITE_BINARY, "sweep", sweep, "--out", dir + "/out", "-j", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto lines = complete_lines(dir + "/out/results.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  const json plan = json::parse(read_text_file(dir + "/out/sweep.json"));
  EXPECT_EQ(plan["command"], "learn");
  for (const auto& line : lines) {
    const json result = json::parse(line);
    EXPECT_EQ(result["status"], "ok") << line;
    EXPECT_EQ(result["metrics"]["/method"], "random_search") << line;
    EXPECT_TRUE(result["metrics"]["/best/forward_distance_m"].is_number()) << line;
    EXPECT_TRUE(fs::exists(dir + "/out/runs/" + result["run"].get<std::string>() + "/learn_report.json"));
  }
  // The sweep's run of seed 2 is what `mite learn` gives by hand.
  const auto by_hand = run_process({MITE_BINARY, "learn", kLearnScenario, "--out", dir + "/by_hand", "--seed", "2", "--set",
                                    "/learn/method=\"random_search\"", "--set", "/learn/iterations=2"});
  ASSERT_EQ(by_hand.exit_code, 0) << by_hand.err;
  const json direct = json::parse(read_text_file(dir + "/by_hand/learn_report.json"));
  const json second = json::parse(lines[1]);
  EXPECT_EQ(second["seed"], 2);
  EXPECT_EQ(second["metrics"]["/best/forward_distance_m"], direct["best"]["forward_distance_m"]);
}

TEST(LearnSweep, AnUnknownCommandOrABadLearnValueIsRefusedByItsPath) {
  const std::string dir = make_temp_dir("learn_sweep_bad");
  const auto refused = [&](const json& sweep, const std::string& expected) {
    const auto r = run_process({MITE_BINARY, "sweep", write_sweep(dir, sweep), "--out", dir + "/out"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing written for bad input";
  };
  refused({{"command", "lern"}, {"scenario", kLearnScenario}}, "/command");
  refused({{"command", "learn"}, {"scenario", kLearnScenario}, {"axes", {{{"pointer", "/learn/trial_s"}, {"values", {1.0, -1.0}}}}}},
          "/axes/0/values/1 (/learn/trial_s=-1.0): /learn/trial_s");
  // A learn scenario is not a run scenario: without /command the sweep says so by its path.
  refused({{"scenario", kLearnScenario}}, "/scenario (");
}

}  // namespace
}  // namespace mite::testing
