#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "scenarios/config/json_reader.hpp"
#include "scenarios/config/load.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;

namespace {
const char* kMinimal = R"({"name": "t", "duration_s": 0.5, "robots": [{"kind": "body", "mass_kg": 2}]})";
}

TEST(Load, MinimalScenarioGetsDocumentedDefaults) {
  const auto c = load_scenario_text(kMinimal, "t.json");
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.duration, 500 * mite::sim::kMillisecond);
  EXPECT_EQ(c.physics.dt, mite::sim::kMillisecond);
  EXPECT_DOUBLE_EQ(c.physics.gravity.z(), -9.81);
  ASSERT_EQ(c.robots.size(), 1u);
  EXPECT_EQ(c.robots[0].name, "robot0");
  EXPECT_DOUBLE_EQ(c.robots[0].body.mass_kg, 2.0);
  EXPECT_EQ(c.outputs.dir, "out/t");
  EXPECT_EQ(c.sha256.size(), 64u);
}

TEST(Load, OverridesApplyBeforeValidationAndChangeTheFingerprint) {
  const auto plain = load_scenario_text(kMinimal, "t.json");
  LoadOptions o;
  o.overrides.push_back(parse_override("/robots/0/mass_kg=0.25"));
  o.overrides.push_back(parse_override("/name=renamed"));
  o.seed = 99;
  const auto c = load_scenario_text(kMinimal, "t.json", o);
  EXPECT_DOUBLE_EQ(c.robots[0].body.mass_kg, 0.25);
  EXPECT_EQ(c.name, "renamed");  // not valid JSON, so taken as a string
  EXPECT_EQ(c.seed, 99u);
  EXPECT_EQ(c.physics.seed, 99u);
  EXPECT_NE(c.sha256, plain.sha256);
}

TEST(Load, FingerprintIgnoresKeyOrderAndWhitespace) {
  const auto a = load_scenario_text(R"({"duration_s": 1, "name": "x"})", "a");
  const auto b = load_scenario_text("{\n  \"name\": \"x\",\n\n  \"duration_s\": 1\n}", "b");
  EXPECT_EQ(a.sha256, b.sha256);
}

TEST(Load, AllProblemsAreReportedNotJustTheFirst) {
  try {
    load_scenario_text(R"({"duration_s": -1, "seed": "x", "robots": [{"kind": "wheel"}], "extra": 1})", "t.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().size(), 4u) << e.what();
  }
}

TEST(Load, MalformedJsonReportsLineAndColumn) {
  try {
    load_scenario_text("{\n  \"a\": 1,\n  \"b\": ]\n}", "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json:3:8: malformed JSON"), std::string::npos) << e.what();
  }
}

TEST(Load, MissingFileAndDirectoryAreRefusedByName) {
  try {
    load_scenario_file("/nonexistent/x.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.json: no such file");
  }
  EXPECT_THROW(load_scenario_file(::testing::TempDir()), InputError);
}

TEST(Load, TasksNamingTheSameWeightsShareOneLoadedNetwork) {
  const auto c = load_scenario_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore_swarm.json");
  std::set<const void*> networks;
  std::size_t tasks = 0;
  for (const auto& robot : c.robots)
    for (const auto& task : robot.tasks)
      if (task.classify) {
        ++tasks;
        ASSERT_NE(task.classify->classifier, nullptr);
        networks.insert(task.classify->classifier.get());
      }
  EXPECT_EQ(tasks, c.robots.size());
  EXPECT_EQ(networks.size(), 1u);
}

TEST(Load, WeightsThatCannotBeReadAreRefusedForEveryTaskNamingThem) {
  const std::string robot =
      R"({"kind": "body", "camera": {"width": 32, "height": 32}, "tasks": [{"kind": "classify", "weights": "/nonexistent/w.safetensors"}]})";
  try {
    load_scenario_text(R"({"duration_s": 1, "robots": [)" + robot + ", " + robot + "]}", "t.json");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/robots/0/tasks/0/weights"), std::string::npos) << what;
    EXPECT_NE(what.find("/robots/1/tasks/0/weights"), std::string::npos) << what;
  }
}

// A misspelt kind is the robot's one problem: its other keys belong to the kind it meant, so
// they are not unknown keys of some other kind.
TEST(Load, ARobotOfAnUnknownKindIsReportedByItsKindAlone) {
  try {
    load_scenario_text(R"({"duration_s": 1, "robots": [{"kind": "quadrotr", "command": {"mode": "waypoints",
      "waypoints": [{"t_s": 0, "position_m": [0, 0, 0.3]}]}, "imu": {"enabled": true}}]})", "t.json");
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_EQ(e.problems()[0], "/robots/0/kind: expected one of \"body\", \"walker\", \"quadrotor\", \"rig\", got \"quadrotr\" "
                               "(did you mean \"quadrotor\"?)");
  }
}

// A file a scenario names is read from the scenario's folder; when it is not there, the
// message says where mite looked.
TEST(Load, AMissingFileIsReportedWithThePathItResolvedTo) {
  const std::string dir = std::filesystem::path(mite::testing::make_temp_dir("load_paths")).lexically_normal().string();
  std::filesystem::create_directories(dir + "/scenes");
  std::ofstream(dir + "/scenes/s.json") << R"({"duration_s": 1,
    "world": {"ground": {"appearance": {"texture": "file", "texture_file": "textures/floor.png"}}},
    "robots": [{"kind": "rig", "waypoints": [{"t_s": 0, "position_m": [0, 0, 0.1]}], "camera": {"width": 32, "height": 32},
      "tasks": [{"kind": "classify", "weights": "../models/w.safetensors"}]}]})";
  try {
    load_scenario_file(dir + "/scenes/s.json");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/world/ground/appearance/texture_file: no such file: textures/floor.png (resolved against the scenario's "
                        "folder to " + dir + "/scenes/textures/floor.png)"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("/robots/0/tasks/0/weights: no such file: ../models/w.safetensors (resolved against the scenario's folder to " +
                        dir + "/models/w.safetensors)"),
              std::string::npos)
        << what;
  }
}

TEST(JsonReader, DidYouMeanFindsCloseKeysOnly) {
  EXPECT_EQ(did_you_mean("duraton_s", {"name", "duration_s", "seed"}).value_or(""), "duration_s");
  EXPECT_EQ(did_you_mean("gravity", {"gravity_m_s2", "dt_s"}).value_or(""), "");
  EXPECT_FALSE(did_you_mean("zzzzzz", {"name", "seed"}).has_value());
}

TEST(JsonReader, RangeDescriptions) {
  EXPECT_EQ(Range::positive().describe(false), "a number > 0");
  EXPECT_EQ(Range::closed(0, 255).describe(false), "a number in [0, 255]");
  EXPECT_EQ(Range::left_open(0, 1).describe(true), "an integer in (0, 1]");
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_FALSE(Range::any().contains(std::nan("")));
}

TEST(JsonReader, KeysWithSlashesAreEscapedInPointers) {
  EXPECT_EQ(json_pointer_escape("a/b~c"), "a~1b~0c");
}

// docs/SCENARIOS.md must document every key the loader reads (as `/path/*/key`).
TEST(Docs, EveryScenarioKeyIsDocumented) {
  std::set<std::string> patterns;
  LoadOptions o;
  o.key_patterns = &patterns;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MITE_SOURCE_DIR) + "/scenarios/examples")) {
    if (entry.path().extension() != ".json") continue;
    load_scenario_file(entry.path().string(), o);
  }
  // Shapes other than the examples' also read radius/length keys; load one of each kind.
  for (const char* kind : {"box", "sphere", "cylinder", "capsule"}) {
    const std::string text = std::string(R"({"duration_s": 1, "robots": [{"kind": "body", "shape": {"kind": ")") + kind + R"("}}]})";
    load_scenario_text(text, "shapes", o);
  }
  // Keys that only some variants read: every quadrotor command mode, a rig, explicit gaits.
  for (const char* robot : {
           R"({"kind": "quadrotor", "command": {"mode": "attitude"}})",
           R"({"kind": "quadrotor", "command": {"mode": "rates"}})",
           R"({"kind": "quadrotor", "command": {"mode": "motors"}})",
           R"({"kind": "quadrotor", "command": {"mode": "waypoints", "waypoints": [{"t_s": 0}]}})",
           R"({"kind": "rig", "waypoints": [{"t_s": 0, "position_m": [0, 0, 0.1]}]})",
           R"({"kind": "walker", "gait": {"legs": [{}, {}, {}, {}]}})",
           R"({"kind": "body", "tasks": [{"kind": "workload", "period_s": 1}]})"}) {
    const std::string text = std::string(R"({"duration_s": 1, "physics": {"solver_iterations": 50}, "robots": [)") + robot + "]}";
    load_scenario_text(text, "variants", o);
  }
  std::ifstream in(std::string(MITE_SOURCE_DIR) + "/docs/SCENARIOS.md");
  std::stringstream doc;
  doc << in.rdbuf();
  ASSERT_FALSE(doc.str().empty());
  for (const auto& p : patterns)
    EXPECT_NE(doc.str().find("`" + p + "`"), std::string::npos) << p << " is not documented in docs/SCENARIOS.md";
  if (const char* dump = std::getenv("MITE_DUMP_KEYS"))
    for (const auto& p : patterns) std::printf("%s%s\n", dump, p.c_str());
}
