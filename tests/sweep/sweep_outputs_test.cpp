// What a finished sweep tells its user: the summary table on stdout (as summary.csv has it),
// summary.html without plots of metrics that never change, and --expect-results, which checks
// the results against a recorded results.jsonl with its own exit code (4).
#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;

// 2 loss probabilities x 2 seeds of lossy_link.json: 4 short runs. sim_time_s is the same in all.
std::string small_sweep(const std::string& dir) {
  const std::string file = dir + "/small_sweep.json";
  std::ofstream(file) << R"({"name": "small", "scenario": ")" << sweep_data("lossy_link.json") << R"(",
    "axes": [{"pointer": "/robots/0/radio/loss_probability", "values": [0, 0.5]}], "seeds": 2,
    "metrics": ["/robots/0/energy/total_j", "/robots/0/tasks/0/latency_s/mean"]})";
  return file;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string piece; std::getline(in, piece, separator);) out.push_back(piece);
  return out;
}

std::string g6(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

class FinishedSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir("sweep_outputs");
    sweep_ = small_sweep(dir_);
    out_ = dir_ + "/out";
    result_ = run_process({MITE_BINARY, "sweep", sweep_, "--out", out_, "-j", "2", "--quiet"});
    ASSERT_EQ(result_.exit_code, 0) << result_.err;
  }
  std::string dir_, sweep_, out_;
  ProcessResult result_;
};

// Every cell's row of summary.csv is on stdout: its axis value, runs ok, and each varying
// metric's mean and std as %.6g; a metric the same in every run (sim_time_s here) is said once.
TEST_F(FinishedSweep, PrintsTheSummaryTableAsSummaryCsvHasIt) {
  const auto csv = split(read_text_file(out_ + "/summary.csv"), '\n');
  ASSERT_EQ(csv.size(), 3u) << "a header and two cells";
  const auto header = split(csv[0], ',');
  const auto summary = nlohmann::json::parse(read_text_file(out_ + "/summary.json"));
  auto column = [&header](const std::string& name) {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return c;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  // Constant: every run gave the same number (summary.json's min and max, cell by cell).
  std::vector<std::string> varying;
  for (const auto& m : summary["metrics"]) {
    std::set<double> values;
    for (const auto& cell : summary["cells"])
      values.insert(cell["metrics"][m.get<std::string>()]["min"].get<double>()),
          values.insert(cell["metrics"][m.get<std::string>()]["max"].get<double>());
    if (values.size() > 1) varying.push_back(m.get<std::string>());
    else
      EXPECT_NE(result_.out.find("same in every run: " + m.get<std::string>() + " = " + g6(*values.begin()) + "\n"), std::string::npos)
          << result_.out;
  }
  ASSERT_FALSE(varying.empty());
  EXPECT_EQ(std::find(varying.begin(), varying.end(), "sim_time_s"), varying.end());
  const std::vector<std::string> out_lines = split(result_.out, '\n');
  bool header_printed = false;
  for (const auto& l : out_lines)
    header_printed = header_printed || (l.find("/robots/0/radio/loss_probability") != std::string::npos &&
                                        l.find(varying[0] + " mean") != std::string::npos && l.find("std") != std::string::npos);
  EXPECT_TRUE(header_printed) << result_.out;
  for (std::size_t row = 1; row < csv.size(); ++row) {
    const auto cells = split(csv[row], ',');
    std::vector<std::string> printed;
    for (const auto& l : out_lines) {
      std::istringstream words(l);
      std::vector<std::string> w;
      for (std::string word; words >> word;) w.push_back(word);
      if (!w.empty() && w[0] == cells[0]) printed = w;
    }
    ASSERT_FALSE(printed.empty()) << "no row for cell " << cells[0] << " in\n" << result_.out;
    std::vector<std::string> expected{cells[0], cells[column("/robots/0/radio/loss_probability")],
                                      cells[column("ok")] + "/" + cells[column("runs")]};
    for (const auto& metric : varying) {
      expected.push_back(g6(std::stod(cells[column(metric + " mean")])));
      expected.push_back(g6(std::stod(cells[column(metric + " std")])));
    }
    EXPECT_EQ(printed, expected) << result_.out;
  }
}

TEST_F(FinishedSweep, SummaryPageDoesNotPlotAMetricThatNeverChanges) {
  const std::string html = read_text_file(out_ + "/summary.html");
  EXPECT_EQ(html.find("aria-label=\"sim_time_s\""), std::string::npos) << "a flat line is no plot";
  EXPECT_NE(html.find("aria-label=\"/robots/0/energy/total_j\""), std::string::npos);
  EXPECT_NE(html.find(">/robots/0/energy/total_j (J)</text>"), std::string::npos) << "the value axis says its unit";
  // The latency is plotted with its unit, or (while it does not change) named as constant.
  EXPECT_TRUE(html.find(">/robots/0/tasks/0/latency_s/mean (s)</text>") != std::string::npos ||
              html.find("<code>/robots/0/tasks/0/latency_s/mean</code> = ") != std::string::npos);
  EXPECT_NE(html.find("Not plotted, the same in every run: <code>sim_time_s</code> = 3"), std::string::npos);
}

TEST_F(FinishedSweep, ExpectResultsPassesOnTheSameResultsAndFailsWithExitFourOnOthers) {
  const std::string recorded = dir_ + "/recorded.jsonl";
  fs::copy_file(out_ + "/results.jsonl", recorded);
  const auto same = run_process({MITE_BINARY, "sweep", sweep_, "--out", dir_ + "/again", "-j", "2", "--quiet", "--expect-results", recorded});
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.out.find("all 4 results equal"), std::string::npos) << same.out;

  // One recorded trace hash changed, one recorded metric changed: both runs are named.
  auto lines = split(read_text_file(recorded), '\n');
  auto first = nlohmann::ordered_json::parse(lines[0]);
  auto last = nlohmann::ordered_json::parse(lines[3]);
  first["trace_hash"] = "0000000000000000";
  last["metrics"]["/robots/0/energy/total_j"] = 1.5;
  const std::string changed = dir_ + "/changed.jsonl";
  std::ofstream(changed) << first.dump() << "\n" << lines[1] << "\n" << lines[2] << "\n" << last.dump() << "\n";
  const auto differ = run_process({MITE_BINARY, "sweep", sweep_, "--out", dir_ + "/third", "--quiet", "--expect-results", changed});
  EXPECT_EQ(differ.exit_code, 4) << differ.err;
  EXPECT_NE(differ.err.find("(2 problems)"), std::string::npos) << differ.err;
  EXPECT_NE(differ.err.find("run " + first["run"].get<std::string>() + ": trace_hash"), std::string::npos) << differ.err;
  EXPECT_NE(differ.err.find("(recorded \"0000000000000000\")"), std::string::npos) << differ.err;
  EXPECT_NE(differ.err.find("run " + last["run"].get<std::string>() + ": /robots/0/energy/total_j"), std::string::npos) << differ.err;
  EXPECT_TRUE(fs::exists(dir_ + "/third/summary.json")) << "the sweep itself finished and wrote everything";
}

TEST(ExpectResults, AFileThatIsNotResultsIsRefusedBeforeAnythingRuns) {
  const std::string dir = make_temp_dir("sweep_expect_bad");
  const std::string sweep = small_sweep(dir);
  std::ofstream(dir + "/bad.jsonl") << "{\"run\": \"0000-x\"}\nnot json\n";
  for (const auto& [file, message] : {std::pair<std::string, std::string>{dir + "/bad.jsonl", dir + "/bad.jsonl:2: invalid JSON"},
                                      {dir + "/missing.jsonl", dir + "/missing.jsonl: no such file"}}) {
    const auto r = run_process({MITE_BINARY, "sweep", sweep, "--out", dir + "/out", "--quiet", "--expect-results", file});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing runs, nothing is written";
  }
}

}  // namespace
}  // namespace mite::testing
