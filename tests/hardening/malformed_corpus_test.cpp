// The malformed-scenario corpus (tests/scenarios/malformed, run by tests/scenarios/
// malformed_test.cpp) is big enough and consistent: every file is a case, every case a file,
// every problem the loader reports for a case names where it is, and every object of a
// scenario has a wrong-type case.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenarios/config/load.hpp"
#include "tests/support/process.hpp"

namespace {

const std::string kDir = std::string(MITE_SOURCE_DIR) + "/tests/scenarios/malformed";

nlohmann::json cases() {
  return nlohmann::json::parse(mite::testing::read_text_file(kDir + "/cases.json.manifest"))["cases"];
}

// Loads one case in process, as `mite validate FILE ARGS` does, and returns its problems.
std::vector<std::string> problems_of(const nlohmann::json& c) {
  const std::string file = kDir + "/" + c.at("file").get<std::string>();
  mite::scenarios::LoadOptions options;
  std::vector<std::string> problems;
  const auto args = c.contains("args") ? c["args"].get<std::vector<std::string>>() : std::vector<std::string>{};
  for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
    if (args[i] != "--set") continue;
    try {
      options.overrides.push_back(mite::scenarios::parse_override(args[i + 1]));
    } catch (const mite::scenarios::InputError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
  if (!problems.empty()) return problems;
  try {
    mite::scenarios::load_scenario_file(file, options);
  } catch (const mite::scenarios::InputError& e) {
    return e.problems();
  }
  return {};
}

}  // namespace

TEST(MalformedCorpus, HasAtLeastFiftyCases) { EXPECT_GE(cases().size(), 50u); }

TEST(MalformedCorpus, EveryFileIsACaseAndEveryCaseAFile) {
  std::set<std::string> listed;
  for (const auto& c : cases()) {
    const std::string file = c.at("file").get<std::string>();
    EXPECT_TRUE(listed.insert(file).second) << file << " is listed twice";
    EXPECT_TRUE(std::filesystem::is_regular_file(kDir + "/" + file)) << file << " is listed but missing";
  }
  for (const auto& entry : std::filesystem::directory_iterator(kDir)) {
    const std::string name = entry.path().filename().string();
    if (name == "cases.json.manifest") continue;
    EXPECT_TRUE(listed.count(name)) << name << " is in the corpus but has no case";
  }
}

TEST(MalformedCorpus, EveryProblemOfEveryCaseNamesWhereItIs) {
  // A JSON pointer ("/robots/0/mass_kg: ..."), the --set argument, or the file itself
  // ("<path>: empty file", "<path>:3:7: malformed JSON ...").
  for (const auto& c : cases()) {
    const std::string file = kDir + "/" + c.at("file").get<std::string>();
    const auto problems = problems_of(c);
    EXPECT_FALSE(problems.empty()) << c["file"] << " was accepted";
    for (const auto& problem : problems) {
      const bool names_a_pointer = problem.rfind("/", 0) == 0 && problem.rfind(file, 0) != 0;
      const bool names_the_set = problem.rfind("--set /", 0) == 0;
      const bool names_the_file = problem.rfind(file + ":", 0) == 0;
      EXPECT_TRUE(names_a_pointer || names_the_set || names_the_file) << c["file"] << ": " << problem;
    }
  }
}

TEST(MalformedCorpus, CoversEveryObjectOfAScenarioWithAWrongType) {
  // The issue asks for wrong types at every level; each of these pointers must appear in some
  // case's expected messages with "expected".
  const std::vector<std::string> levels = {"/world", "/world/obstacles", "/robots/0/camera", "/robots/0/camera/noise",
                                           "/robots/0/tasks", "/robots/0/battery", "/robots/0/prices",
                                           "/robots/0/radio", "/robots/0/imu", "/robots/0/gait",
                                           "/robots/0/controller", "/robots/0/waypoints"};
  for (const auto& level : levels) {
    bool covered = false;
    for (const auto& c : cases())
      for (const auto& expected : c["expect"]) {
        const std::string message = expected.get<std::string>();
        covered = covered || (message.rfind(level + ":", 0) == 0 && message.find("expected") != std::string::npos);
      }
    EXPECT_TRUE(covered) << "no malformed case gives " << level << " a wrong type";
  }
}
