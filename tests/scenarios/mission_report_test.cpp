// How a mission's outcome reads (docs/MISSION.md, docs/REPORT.md): report.json keeps null for
// "none" (no target found, no return), report.html and the terminal summary word it, and the
// section's heading does not repeat the task's kind as its name.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "autonomy/explore/grid_map.hpp"
#include "scenarios/report/mission_html.hpp"
#include "scenarios/tasks/mission_geometry.hpp"
#include "scenarios/tasks/mission_report.hpp"
#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;
using nlohmann::json;

namespace {

struct ShortMission {
  json report;
  std::string html;
  std::string terminal;
};

// Five seconds of the closed-loop search: too short to confirm any card or to turn home.
ShortMission run_short_mission() {
  const std::string out = mite::testing::make_temp_dir("mission_report") + "/out";
  const auto r = run_process({MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore.json", "--out", out,
                              "--set", "/duration_s=5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  ShortMission m{json::parse(read_text_file(out + "/report.json")), read_text_file(out + "/report.html"), r.out};
  std::filesystem::remove_all(out);
  return m;
}

// From the mission's heading to the next section's.
std::string mission_part(const std::string& html) {
  const auto from = html.find("<h3>Mission");
  if (from == std::string::npos) return "";
  return html.substr(from, html.find("<h3>", from + 4) - from);
}

}  // namespace

TEST(MissionReport, NothingFoundReadsAsNoTargetFoundNotNull) {
  const ShortMission m = run_short_mission();
  ASSERT_FALSE(m.report.is_null());
  const json& row = m.report["robots"][0]["mission"][0];
  ASSERT_EQ(row["targets_found"], 0) << "the premise: nothing found in 5 s";
  EXPECT_TRUE(row["energy_per_found_target_j"].is_null()) << "report.json keeps null (docs/REPORT.md)";
  EXPECT_TRUE(row["return"]["at_s"].is_null());

  const std::string section = mission_part(m.html);
  ASSERT_FALSE(section.empty());
  EXPECT_EQ(section.rfind("<h3>Mission</h3>", 0), 0u) << section.substr(0, 80);
  EXPECT_EQ(m.html.find("Mission mission"), std::string::npos);
  EXPECT_EQ(section.find("null"), std::string::npos) << "a reader sees words, not JSON's null";
  EXPECT_NE(section.find("— (no target found)"), std::string::npos);
  EXPECT_NE(section.find("was still out when the run ended"), std::string::npos);

  std::istringstream lines(m.terminal);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(first.rfind("mission    FAILURE: scout found 0 of 2 targets", 0), 0u) << first;
  EXPECT_NE(first.find("never turned home"), std::string::npos) << first;
  EXPECT_NE(second.find("no target found"), std::string::npos) << second;
  for (const std::string& line : {first, second}) EXPECT_EQ(line.find("null"), std::string::npos) << line;
}

TEST(MissionReport, TheHeadingNamesATaskOnlyWhenItsNameSaysMoreThanItsKind) {
  const ShortMission m = run_short_mission();
  ASSERT_FALSE(m.report.is_null());
  json robot = m.report["robots"][0];
  robot["mission"][0]["task"] = "search";
  EXPECT_NE(mite::scenarios::mission_section(robot).find("<h3>Mission <span class=\"muted\">(task search)</span></h3>"),
            std::string::npos);
  // With a battery and a find, the numbers show.
  robot["mission"][0]["energy_per_found_target_j"] = 0.25;
  const std::string section = mite::scenarios::mission_section(robot);
  EXPECT_NE(section.find("<td>0.25</td>"), std::string::npos);
  EXPECT_EQ(section.find("no target found"), std::string::npos);
}

namespace {

// A boot (class 9) at (1, 0) and a trouser card (class 1) at (0, 1), both targets.
mite::scenarios::MissionConfig two_targets() {
  mite::scenarios::MissionConfig m;
  m.class_names = {"T-shirt/top", "Trouser", "Pullover", "Dress", "Coat", "Sandal", "Shirt", "Sneaker", "Bag", "Ankle boot"};
  m.targets = {9, 1};
  m.arena_min_m = {-1, -1};
  m.arena_max_m = {2, 2};
  m.cards = {{"boot", {1, 0, 0.1}, 9}, {"trouser", {0, 1, 0.1}, 1}};
  return m;
}

mite::scenarios::MissionLog home_with(const mite::scenarios::MissionConfig& m, std::vector<mite::scenarios::MissionLog::Received> received) {
  mite::scenarios::MissionLog log;
  log.task = "mission";
  log.end_reason = "home";
  log.ended_at = 30 * mite::sim::kSecond;
  log.true_coverage = mite::explore::make_grid(mite::scenarios::grid_spec(m));
  log.received = std::move(received);
  return log;
}

}  // namespace

// A teammate's false find stopped the search for its class: the robot came home believing every
// target found, and the report says it was not (only true finds count, its own or received).
TEST(MissionReport, AReceivedFalseFindIsScoredFalseAndTheMissionFails) {
  const auto m = two_targets();
  const auto s = mite::sim::kSecond;
  const json trusted_a_false_one = mite::scenarios::mission_json(
      m, home_with(m, {{"scout_0", 9, 10 * s, 11 * s, {1.1, 0.1, 0}}, {"scout_0", 1, 12 * s, 13 * s, {1.5, -0.8, 0}}}));
  EXPECT_EQ(trusted_a_false_one["targets_found"], 0) << "its own finds only";
  EXPECT_EQ(trusted_a_false_one["targets_reported"], 1);
  EXPECT_EQ(trusted_a_false_one["false_reports_received"], 1);
  EXPECT_FALSE(trusted_a_false_one["success"]);
  EXPECT_EQ(trusted_a_false_one["cards_received"][0]["card"], "boot");
  EXPECT_TRUE(trusted_a_false_one["cards_received"][0]["correct"]);
  EXPECT_FALSE(trusted_a_false_one["cards_received"][1]["correct"]);
  EXPECT_EQ(trusted_a_false_one["targets"][0]["reported"]["from"], "scout_0");
  EXPECT_FALSE(trusted_a_false_one["targets"][1]["reported"]["correct"]);
  json robot = {{"mission", json::array({trusted_a_false_one})}};
  const std::string section = mite::scenarios::mission_section(robot);
  EXPECT_NE(section.find("reported by scout_0 at 11 s (a true find)"), std::string::npos);
  EXPECT_NE(section.find("reported by scout_0 at 13 s (a false find: no such card there)"), std::string::npos);

  // A later true report of the trouser: every target truly found by the team, and home.
  const json both_true = mite::scenarios::mission_json(
      m, home_with(m, {{"scout_0", 9, 10 * s, 11 * s, {1.1, 0.1, 0}}, {"scout_0", 1, 12 * s, 13 * s, {1.5, -0.8, 0}},
                       {"scout_0", 1, 20 * s, 21 * s, {0.1, 0.9, 0}}}));
  EXPECT_TRUE(both_true["success"]);
  EXPECT_EQ(both_true["targets_reported"], 2);
  EXPECT_TRUE(both_true["targets"][1]["reported"]["correct"]);
  EXPECT_EQ(both_true["targets"][1]["reported"]["received_at_s"], 21.0);
}
