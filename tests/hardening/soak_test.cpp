// The soak scenario (scenarios/experiments/soak.json, docs/RELIABILITY.md "Soak") shortened to
// two simulated minutes, with the drainer's battery made small enough to run out at about a
// minute: the report must add up (totals = categories = components, battery = capacity - used,
// the CSV ends where the report does), and the robot whose battery ran out must stop.
// And memory flat in simulated time: a cheap run of 10^5 simulated seconds, its RSS sampled.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace {

using nlohmann::json;

constexpr double kDurationS = 120.0;

// Joules are femtojoule integers divided by 1e15, so sums agree to rounding of the doubles.
void expect_joules_eq(double a, double b, const std::string& what) {
  EXPECT_NEAR(a, b, 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}) + 1e-15) << what;
}

std::vector<std::vector<double>> csv_rows(const std::string& path, std::vector<std::string>* header) {
  std::istringstream in(mite::testing::read_text_file(path));
  std::string line;
  std::vector<std::vector<double>> rows;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header->push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(cell.empty() ? NAN : std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

class ShortSoak : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(mite::testing::make_temp_dir("soak") + "/out");
    const auto r = mite::testing::run_process({MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/experiments/soak.json",
                                               "--out", *out_, "--trace", "--set", "/duration_s=" + std::to_string(kDurationS),
                                               "--set", "/robots/0/battery/capacity_j=0.0013"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    report_ = new json(json::parse(mite::testing::read_text_file(*out_ + "/report.json")));
  }
  static const json& robot(const std::string& name) {
    for (const auto& r : (*report_)["robots"])
      if (r["name"] == name) return r;
    throw std::runtime_error("no robot " + name);
  }
  static std::string* out_;
  static json* report_;
};
std::string* ShortSoak::out_ = nullptr;
json* ShortSoak::report_ = nullptr;

TEST_F(ShortSoak, EveryRobotsEnergyAddsUp) {
  ASSERT_NE(report_, nullptr);
  EXPECT_DOUBLE_EQ((*report_)["sim_time_s"].get<double>(), kDurationS);
  ASSERT_EQ((*report_)["robots"].size(), 4u);
  for (const auto& r : (*report_)["robots"]) {
    const std::string name = r["name"];
    const json& e = r["energy"];
    const double total = e["total_j"].get<double>();
    EXPECT_GT(total, 0.0) << name;
    double categories = 0.0;
    for (const auto& [category, joules] : e["by_category"].items()) {
      categories += joules.get<double>();
      double components = 0.0;
      for (const auto& c : e["components"])
        if (c["category"] == category) components += c["joules"].get<double>();
      expect_joules_eq(components, joules.get<double>(), name + ": components of " + category);
    }
    expect_joules_eq(categories, total, name + ": categories");
    if (!r["battery"].is_null())
      expect_joules_eq(r["battery"]["remaining_j"].get<double>(), r["battery"]["capacity_j"].get<double>() - total,
                       name + ": battery left = capacity - used");

    // The energy CSV: cumulative, never decreasing, ending at the report's totals.
    std::vector<std::string> header;
    const auto rows = csv_rows(*out_ + "/" + r["energy_csv"].get<std::string>(), &header);
    ASSERT_GE(rows.size(), 2u) << name;
    const auto column = [&](const std::string& h) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), h) - header.begin());
    };
    const std::size_t t = column("time_s"), tot = column("total_j");
    ASSERT_LT(tot, header.size());
    for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GE(rows[i][tot], rows[i - 1][tot]) << name << " row " << i;
    EXPECT_DOUBLE_EQ(rows.back()[t], kDurationS) << name;
    expect_joules_eq(rows.back()[tot], total, name + ": CSV end = report");
    for (const auto& [category, joules] : e["by_category"].items())
      expect_joules_eq(rows.back()[column(category + "_j")], joules.get<double>(), name + ": CSV " + category);
  }
}

TEST_F(ShortSoak, TheDrainedRobotStopsAndTheOthersGoOn) {
  ASSERT_NE(report_, nullptr);
  const json& drainer = robot("drainer");
  ASSERT_FALSE(drainer["battery"]["depleted_at_s"].is_null()) << "the drainer's battery must run out";
  const double depleted_at = drainer["battery"]["depleted_at_s"].get<double>();
  EXPECT_GT(depleted_at, 10.0);
  EXPECT_LT(depleted_at, kDurationS - 10.0);
  EXPECT_LE(drainer["battery"]["remaining_j"].get<double>(), 0.0);
  // The workload runs once a second from t = 0 up to the depletion, and never after.
  const auto invocations = drainer["tasks"][0]["invocations"].get<std::int64_t>();
  EXPECT_GE(invocations, static_cast<std::int64_t>(std::floor(depleted_at)));
  EXPECT_LE(invocations, static_cast<std::int64_t>(std::floor(depleted_at)) + 1);
  for (const std::string name : {"relay", "scout"}) {
    EXPECT_TRUE(robot(name)["battery"]["depleted_at_s"].is_null()) << name;
    EXPECT_GT(robot(name)["battery"]["remaining_j"].get<double>(), 0.0) << name;
  }
  EXPECT_EQ(robot("relay")["tasks"][0]["invocations"].get<std::int64_t>(), static_cast<std::int64_t>(kDurationS / 2.0) + 1);
  // The scout's camera (0.5 Hz) fed every frame to VO.
  const auto frames = robot("scout")["camera"]["frames"].get<std::int64_t>();
  EXPECT_GE(frames, static_cast<std::int64_t>(kDurationS * 0.5));
  EXPECT_EQ(robot("scout")["navigation"][0]["frames"].get<std::int64_t>(), frames);

  // Nothing of the drainer's happens after its depletion but the end-of-run energy record and
  // the state samples every body gets; its energy stays where it was.
  std::ifstream trace(*out_ + "/trace.jsonl");
  std::string line;
  std::int64_t after = 0, depleted_records = 0;
  const auto depleted_ns = static_cast<std::int64_t>(std::llround(depleted_at * 1e9));
  while (std::getline(trace, line)) {
    const json record = json::parse(line);
    const std::string source = record["source"], kind = record["kind"];
    if (source.rfind("drainer", 0) != 0) continue;
    depleted_records += kind == "depleted";
    if (record["t_ns"].get<std::int64_t>() > depleted_ns && kind != "state" && kind != "energy") ++after;
  }
  EXPECT_EQ(depleted_records, 1);
  EXPECT_EQ(after, 0) << "the drainer did something after its battery ran out";
  std::vector<std::string> header;
  const auto rows = csv_rows(*out_ + "/" + drainer["energy_csv"].get<std::string>(), &header);
  const std::size_t tot = static_cast<std::size_t>(std::find(header.begin(), header.end(), "total_j") - header.begin());
  for (const auto& row : rows)
    if (row[1] > depleted_at) expect_joules_eq(row[tot], drainer["energy"]["total_j"].get<double>(), "drainer after depletion");
}

// VmRSS of process `pid` in KiB, or -1 once it has exited.
long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// 10^5 simulated seconds of one floating body (no contacts, dt 0.1 s: 10^6 physics steps),
// with 2 x 10^5 energy rows. Before the rows were written as the run went, they were kept until
// the end: RSS grew by about 70 bytes a row (14 MB here, 7 GB for 10^7 s at 0.1 s rows). Now the
// RSS late in the simulation must be within 2 MiB of the RSS a tenth of the way in.
//
// Only the simulation is measured: after it, the report is built (its memory is bounded, the
// CSV thinned to a fixed number of plotted rows, docs/REPORT_HTML.md) and that grows RSS by a
// few MiB however long the run (1.3 MiB here, 2.7 MiB on a CI machine). How far the simulation
// has got is read from the staged energy CSV, written as the run goes: a sample counts while the
// file is still shorter than it ends, which it reaches only at the end-of-simulation flush.
TEST(MemorySoak, RssIsFlatOverAHundredThousandSimulatedSeconds) {
  const std::string out = mite::testing::make_temp_dir("memory_soak") + "/out";
  const auto p = mite::testing::start_mite(
      {"run", std::string(MITE_SOURCE_DIR) + "/tests/hardening/data/long_float.json", "--out", out, "--quiet"});
  const std::string staged_csv = out + "/.mite-run." + std::to_string(p.pid) + "/energy_float.csv";
  struct Sample {
    long rss_kib;
    std::uintmax_t csv_bytes;
  };
  std::vector<Sample> samples;
  int status = 0;
  while (::waitpid(p.pid, &status, WNOHANG) == 0) {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(staged_csv, ec);
    const long kib = rss_kib(p.pid);
    if (!ec && kib > 0) samples.push_back({kib, bytes});
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << mite::testing::read_text_file(p.err_path);
  const std::uintmax_t final_bytes = std::filesystem::file_size(out + "/energy_float.csv");
  std::vector<long> early, late;
  for (const Sample& s : samples) {
    if (s.csv_bytes >= final_bytes) continue;  // the simulation is over: the report is being built
    if (s.csv_bytes >= final_bytes / 10 && early.empty()) early.push_back(s.rss_kib);
    if (s.csv_bytes >= final_bytes / 2) late.push_back(s.rss_kib);
  }
  ASSERT_FALSE(early.empty()) << "no sample a tenth of the way in (" << samples.size() << " samples)";
  ASSERT_GE(late.size(), 20u) << "the run was too short to sample";
  const long late_max = *std::max_element(late.begin(), late.end());
  EXPECT_LE(late_max - early.front(), 2048) << "RSS grew from " << early.front() << " KiB a tenth of the way in to "
                                            << late_max << " KiB (" << late.size() << " samples in the second half)";
  // The rows are all there: one at t = 0 and every 0.5 s to the end.
  std::ifstream csv(out + "/energy_float.csv");
  const auto lines = std::count(std::istreambuf_iterator<char>(csv), std::istreambuf_iterator<char>(), '\n');
  EXPECT_EQ(lines, 1 + 200001);
}

}  // namespace
