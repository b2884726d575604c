// A malformed sweep file is refused before anything runs: exit code 2, every problem named by
// its JSON pointer in the sweep file, and no output folder created. Two sets: cases built here
// from a template, and the files of tests/sweep/malformed (part of the malformed-input corpus of
// docs/RELIABILITY.md), each listed in its cases.json.manifest with the messages it must give.
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;

struct Case {
  const char* name;
  std::string json;
  const char* expected;  // a line of the message
};

std::string scenario() { return "\"scenario\": \"" + sweep_data("lossy_link.json") + "\""; }
std::string loss_axis(const std::string& values) {
  return R"("axes": [{"pointer": "/robots/0/radio/loss_probability", "values": )" + values + "}]";
}

// Test names show the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class MalformedSweep : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedSweep, IsRefusedWithItsJsonPathAndWritesNothing) {
  const Case& c = GetParam();
  const std::string dir = make_temp_dir("sweep_bad");
  const std::string file = dir + "/sweep.json", out = dir + "/out";
  std::ofstream(file) << c.json;
  const auto r = run_process({MITE_BINARY, "sweep", file, "--out", out});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("mite: invalid input"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << "expected\n  " << c.expected << "\nin\n" << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for bad input";
}

INSTANTIATE_TEST_SUITE_P(
    Sweeps, MalformedSweep,
    ::testing::Values(
        Case{"missing_scenario", "{" + loss_axis("[0]") + "}", "/scenario: missing required key"},
        Case{"empty_values", "{" + scenario() + ", " + loss_axis("[]") + "}", "/axes/0/values: expected a non-empty array"},
        Case{"empty_axes", "{" + scenario() + R"(, "axes": []})", "/axes: expected a non-empty array"},
        Case{"axis_without_pointer", "{" + scenario() + R"(, "axes": [{"values": [1]}]})", "/axes/0/pointer: missing required key"},
        Case{"values_and_range", "{" + scenario() + R"(, "axes": [{"pointer": "/a", "values": [1], "range": {"start": 0, "stop": 1, "step": 1}}]})",
             "/axes/0: expected either \"values\" or \"range\", not both"},
        Case{"zero_step", "{" + scenario() + R"(, "axes": [{"pointer": "/duration_s", "range": {"start": 1, "stop": 2, "step": 0}}]})",
             "/axes/0/range/step: expected a number in (0, 1e+15]"},
        Case{"stop_before_start", "{" + scenario() + R"(, "axes": [{"pointer": "/duration_s", "range": {"start": 2, "stop": 1, "step": 1}}]})",
             "/axes/0/range/stop: expected a number >= start (2), got 1"},
        Case{"huge_range", "{" + scenario() + R"(, "axes": [{"pointer": "/duration_s", "range": {"start": 1, "stop": 2, "step": 1e-9}}]})",
             "/axes/0/range: gives 1000000001 values, more than the limit of 10000"},
        Case{"typo_key", "{" + scenario() + ", " + loss_axis("[0]") + R"(, "seed": 3})", "/seed: unknown key (did you mean \"seeds\"?)"},
        Case{"axis_typo_key", "{" + scenario() + R"(, "axes": [{"pointer": "/duration_s", "valeus": [1]}]})",
             "/axes/0/valeus: unknown key (did you mean \"values\"?)"},
        Case{"negative_seed", "{" + scenario() + ", " + loss_axis("[0]") + R"(, "seeds": [1, -2]})",
             "/seeds/1: expected an integer in [0, 18446744073709551615], got -2"},
        Case{"seed_axis", "{" + scenario() + R"(, "axes": [{"pointer": "/seed", "values": [1, 2]}]})",
             "/axes/0/pointer: the seed is swept by /seeds, not by an axis"},
        Case{"value_the_scenario_refuses", "{" + scenario() + ", " + loss_axis("[0, 2]") + "}",
             "/axes/0/values/1 (/robots/0/radio/loss_probability=2): /robots/0/radio/loss_probability: expected a number in [0, 1), got 2"},
        Case{"wall_clock_metric", "{" + scenario() + ", " + loss_axis("[0]") + R"(, "metrics": ["/wall_time_s"]})", "/metrics/0: \"/wall_time_s\" measures the machine"},
        Case{"bad_metric_pointer", "{" + scenario() + ", " + loss_axis("[0]") + R"(, "metrics": ["robots/0"]})",
             "/metrics/0: expected a JSON pointer into report.json"},
        Case{"missing_scenario_file", R"({"scenario": "nowhere.json", "axes": [{"pointer": "/duration_s", "values": [1]}]})", "nowhere.json: no such file"},
        Case{"not_json", "{\"scenario\": ", "invalid JSON"}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

const std::string kCorpus = std::string(MITE_SOURCE_DIR) + "/tests/sweep/malformed";

nlohmann::json corpus_cases() {
  return nlohmann::json::parse(read_text_file(kCorpus + "/cases.json.manifest"))["cases"];
}

// The problem lines of a refusal ("mite: invalid input (N problems):" then one per line).
std::vector<std::string> problem_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream in(err);
  std::string line;
  bool listing = false;
  while (std::getline(in, line)) {
    if (line.rfind("mite: invalid input", 0) == 0) listing = true;
    else if (listing && line.rfind("  ", 0) == 0) lines.push_back(line.substr(2));
  }
  return lines;
}

// `mite sweep FILE --out OUT`: exit 2, the expected messages, every problem starting with a JSON
// pointer or the sweep file's own path, and no OUT.
// `problems`, when given, is how many there must be (a wrong type is one problem, not two).
void expect_refused(const std::string& file, const std::vector<std::string>& expected, const std::string& label,
                    std::optional<std::size_t> problem_count = std::nullopt) {
  const std::string out = make_temp_dir("sweep_corpus") + "/out";
  const auto r = run_process({MITE_BINARY, "sweep", file, "--out", out, "-j", "1"});
  EXPECT_EQ(r.exit_code, 2) << label << "\n" << r.err;
  for (const auto& e : expected)
    EXPECT_NE(r.err.find(e), std::string::npos) << label << ": expected a message containing\n  " << e << "\ngot\n" << r.err;
  const auto problems = problem_lines(r.err);
  EXPECT_FALSE(problems.empty()) << label << ": no problem listed\n" << r.err;
  if (problem_count) {
    EXPECT_EQ(problems.size(), *problem_count) << label << "\n" << r.err;
  }
  for (const auto& p : problems) {
    const bool names_a_pointer = p.rfind("/", 0) == 0 && p.rfind(file, 0) != 0;
    const bool names_the_file = p.rfind(file + ":", 0) == 0;
    EXPECT_TRUE(names_a_pointer || names_the_file) << label << ": a problem that does not say where: " << p;
  }
  EXPECT_FALSE(fs::exists(out)) << label << ": nothing may be written for bad input";
}

TEST(MalformedSweepCorpus, EveryFileIsACaseAndEveryCaseAFile) {
  std::set<std::string> listed;
  for (const auto& c : corpus_cases()) {
    const std::string file = c.at("file").get<std::string>();
    EXPECT_TRUE(listed.insert(file).second) << file << " is listed twice";
    EXPECT_TRUE(fs::is_regular_file(kCorpus + "/" + file)) << file << " is listed but missing";
    EXPECT_FALSE(c.at("expect").empty()) << file << " expects no message";
  }
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "cases.json.manifest") continue;
    EXPECT_TRUE(listed.count(name)) << name << " is in the corpus but has no case";
  }
  EXPECT_GE(listed.size(), 15u);
}

TEST(MalformedSweepCorpus, EveryCaseIsRefusedWithItsPathAndWritesNothing) {
  for (const auto& c : corpus_cases()) {
    const std::string file = kCorpus + "/" + c.at("file").get<std::string>();
    std::vector<std::string> expected;
    for (const auto& e : c.at("expect")) {
      std::string message = e.get<std::string>();
      // "$FILE" stands for the sweep file's path, "$DATA" for tests/sweep/data (paths differ per checkout).
      for (const auto& [token, value] : {std::pair<std::string, std::string>{"$FILE", file}, {"$DATA", std::string(MITE_SOURCE_DIR) + "/tests/sweep/data"}})
        for (auto at = message.find(token); at != std::string::npos; at = message.find(token, at + value.size()))
          message.replace(at, token.size(), value);
      expected.push_back(message);
    }
    std::optional<std::size_t> count;
    if (c.contains("problems")) count = c["problems"].get<std::size_t>();
    expect_refused(file, expected, c["file"].get<std::string>(), count);
  }
}

TEST(MalformedSweepCorpus, ADirectoryIsNotASweepFile) {
  expect_refused(kCorpus, {kCorpus + ": is a directory, not a file"}, "the corpus directory");
}

// A sweep file's own problems, the base scenario's and the axis values' are reported in one
// round, not one after another as each is fixed.
TEST(MalformedSweepAllAtOnce, TheFilesTheScenariosAndTheValuesProblemsComeTogether) {
  const std::string dir = fs::path(make_temp_dir("sweep_at_once")).lexically_normal().string();
  std::ofstream(dir + "/base.json") << R"({"name": "b", "duration_s": -1, "robots": [{"kind": "body", "radio": {"loss_probability": 0.1}}]})";
  std::ofstream(dir + "/sweep.json") << R"({"scenario": "base.json", "seed": 3,
    "axes": [{"pointer": "/robots/0/radio/loss_probability", "values": [0, 2]}]})";
  const auto r = run_process({MITE_BINARY, "sweep", dir + "/sweep.json", "--out", dir + "/out"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto problems = problem_lines(r.err);
  ASSERT_EQ(problems.size(), 3u) << r.err;
  EXPECT_EQ(problems[0], "/seed: unknown key (did you mean \"seeds\"?)");
  EXPECT_EQ(problems[1], "/scenario (" + dir + "/base.json): /duration_s: expected a number in (0, 10000000], got -1");
  EXPECT_EQ(problems[2], "/axes/0/values/1 (/robots/0/radio/loss_probability=2): /robots/0/radio/loss_probability: expected a number in "
                         "[0, 1), got 2")
      << "the base scenario's own problem is not repeated for each value";
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
}  // namespace mite::testing
