// Sweeps end to end: the same results for any -j; an interrupted sweep (SIGINT, SIGTERM, SIGHUP, SIGKILL, a
// torn last line) resumed to exactly the results of an uninterrupted one; resume rules.
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t kRuns = 12;  // lossy_sweep.json: 2 x 2 cells x 3 seeds

std::vector<std::string> sorted_lines(const std::string& path) {
  auto lines = complete_lines(path);
  std::sort(lines.begin(), lines.end());
  return lines;
}

class SweepRuns : public ::testing::Test {
 protected:
  // One uninterrupted -j 2 sweep is the reference every other test compares with (ctest runs
  // each test in its own process, so this runs once per test: two workers halve its time).
  static void SetUpTestSuite() {
    reference_dir_ = new std::string(make_temp_dir("sweep_ref") + "/out");
    const auto r = run_process({MITE_BINARY, "sweep", sweep_data("lossy_sweep.json"), "--out", *reference_dir_, "-j", "2", "--quiet"});
    reference_exit_ = r.exit_code;
    reference_err_ = new std::string(r.err);
  }
  static void TearDownTestSuite() {
    delete reference_dir_;
    delete reference_err_;
  }
  void SetUp() override { ASSERT_EQ(reference_exit_, 0) << *reference_err_; }
  static std::string reference(const std::string& file) { return *reference_dir_ + "/" + file; }

  static std::string* reference_dir_;
  static std::string* reference_err_;
  static int reference_exit_;
};
std::string* SweepRuns::reference_dir_ = nullptr;
std::string* SweepRuns::reference_err_ = nullptr;
int SweepRuns::reference_exit_ = -1;

TEST_F(SweepRuns, ReferenceHasEveryRunOnceWithItsMetrics) {
  const auto lines = complete_lines(reference("results.jsonl"));
  ASSERT_EQ(lines.size(), kRuns);
  std::set<std::string> ids;
  std::set<std::string> lossy_offload_hashes;
  for (const auto& text : lines) {
    const auto line = nlohmann::json::parse(text);
    ids.insert(line["run"].get<std::string>());
    EXPECT_EQ(line["exit_code"], 0);
    EXPECT_EQ(line["sim_time_s"], 3.0);
    EXPECT_TRUE(line["metrics"]["/robots/0/energy/total_j"].is_number()) << text;
    EXPECT_FALSE(line.contains("wall_time_s")) << "wall-clock time would make the results differ between runs";
    EXPECT_TRUE(fs::exists(reference("runs/" + line["run"].get<std::string>() + "/report.json")));
    if (line["overrides"]["/robots/0/radio/loss_probability"] == 0.3 && line["overrides"]["/robots/0/tasks/0/placement"] == "offload")
      lossy_offload_hashes.insert(line["trace_hash"].get<std::string>());
  }
  EXPECT_EQ(ids.size(), kRuns);
  // Seeds matter where radio loss draws random numbers.
  EXPECT_EQ(lossy_offload_hashes.size(), 3u);

  const auto summary = nlohmann::json::parse(read_text_file(reference("summary.json")));
  ASSERT_EQ(summary["cells"].size(), 4u);
  for (const auto& cell : summary["cells"]) {
    EXPECT_EQ(cell["ok"], 3);
    const auto& energy = cell["metrics"]["/robots/0/energy/total_j"];
    EXPECT_EQ(energy["n"], 3);
    EXPECT_LE(energy["min"].get<double>(), energy["mean"].get<double>());
    EXPECT_GE(energy["max"].get<double>(), energy["mean"].get<double>());
  }
  // Lossy offloading retransmits: it costs more, and varies by seed.
  const auto& lossy = summary["cells"][3]["metrics"]["/robots/0/energy/total_j"];
  const auto& clean = summary["cells"][1]["metrics"]["/robots/0/energy/total_j"];
  EXPECT_GT(lossy["mean"].get<double>(), clean["mean"].get<double>());
  EXPECT_GT(lossy["std"].get<double>(), 0.0);
  EXPECT_EQ(clean["std"].get<double>(), 0.0);
  EXPECT_NEAR(lossy["stderr"].get<double>(), lossy["std"].get<double>() / std::sqrt(3.0), 1e-15);
  const std::string csv = read_text_file(reference("summary.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_NE(csv.find("/robots/0/energy/total_j mean"), std::string::npos);
}

TEST_F(SweepRuns, OneWorkerGivesByteIdenticalResultsToTwo) {
  const std::string out = make_temp_dir("sweep_j1") + "/out";
  const auto r = run_process({MITE_BINARY, "sweep", sweep_data("lossy_sweep.json"), "--out", out, "-j", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(sorted_lines(out + "/results.jsonl"), sorted_lines(reference("results.jsonl")));
  // The finished log is rewritten in run-id order, so even the unsorted bytes agree.
  EXPECT_EQ(read_text_file(out + "/results.jsonl"), read_text_file(reference("results.jsonl")));
  EXPECT_EQ(read_text_file(out + "/summary.json"), read_text_file(reference("summary.json")));
  EXPECT_EQ(read_text_file(out + "/summary.csv"), read_text_file(reference("summary.csv")));
  EXPECT_EQ(read_text_file(out + "/summary.html"), read_text_file(reference("summary.html")));
  EXPECT_EQ(r.err, "") << "no progress line when stderr is not a terminal";
}

void interrupt_and_resume(const std::string& reference_dir, int signal_number, bool tear_last_line) {
  const std::string out = make_temp_dir("sweep_kill") + "/out";
  const std::string results = out + "/results.jsonl";
  const auto sweep = start_mite({"sweep", sweep_data("lossy_sweep.json"), "--out", out, "-j", "2"});
  wait_for_lines(results, 3, 60);
  ::kill(sweep.pid, signal_number);
  const int code = wait_exit_code(sweep);
  const auto kept = complete_lines(results);
  if (signal_number != SIGKILL) {  // SIGINT, SIGTERM, SIGHUP: stopped in order, exit 128 + the signal
    EXPECT_EQ(code, 128 + signal_number) << read_text_file(sweep.err_path);
    EXPECT_NE(read_text_file(sweep.err_path).find("--resume"), std::string::npos);
  } else {
    EXPECT_EQ(code, 128 + SIGKILL);
  }
  ASSERT_GE(kept.size(), 3u);
  ASSERT_LT(kept.size(), kRuns) << "the sweep finished before it could be interrupted";
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  if (tear_last_line) {
    // What a kill in the middle of a write leaves: half a line, no newline.
    std::ofstream(results, std::ios::app) << kept.back().substr(0, kept.back().size() / 2);
  }
  const auto resumed = run_process({MITE_BINARY, "sweep", sweep_data("lossy_sweep.json"), "--out", out, "-j", "2", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(kept.size()) + " already done"), std::string::npos) << resumed.out;
  EXPECT_EQ(sorted_lines(results), sorted_lines(reference_dir + "/results.jsonl"));
  EXPECT_EQ(read_text_file(out + "/summary.json"), read_text_file(reference_dir + "/summary.json"));
  EXPECT_EQ(read_text_file(out + "/summary.csv"), read_text_file(reference_dir + "/summary.csv"));
}

TEST_F(SweepRuns, SigintKeepsFinishedRunsAndResumeCompletesExactlyOnce) { interrupt_and_resume(*reference_dir_, SIGINT, false); }

TEST_F(SweepRuns, SigtermKeepsFinishedRunsAndResumeCompletesExactlyOnce) { interrupt_and_resume(*reference_dir_, SIGTERM, false); }

TEST_F(SweepRuns, SighupKeepsFinishedRunsAndResumeCompletesExactlyOnce) { interrupt_and_resume(*reference_dir_, SIGHUP, false); }

TEST_F(SweepRuns, SigkillKeepsFinishedRunsAndResumeCompletesExactlyOnce) { interrupt_and_resume(*reference_dir_, SIGKILL, false); }

TEST_F(SweepRuns, ResumeCutsATornLastLine) { interrupt_and_resume(*reference_dir_, SIGKILL, true); }

#ifdef MITE_MPIEXEC
TEST_F(SweepRuns, TwoMpiRanksGiveTheSameOutputsAsALocalSweep) {
  const std::string out = make_temp_dir("sweep_mpi") + "/out";
  std::vector<std::string> command{MITE_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-n", "2"};
#if defined(__SANITIZE_ADDRESS__)
  // OpenMPI is built without frame pointers: LeakSanitizer's fast unwinder stops at its first
  // frame, and what OpenMPI keeps until exit cannot be matched to the OpenMPI suppressions of
  // tests/sanitizers/lsan.supp. The slow unwinder sees the whole stack.
  command.insert(command.end(), {"-x", "ASAN_OPTIONS=fast_unwind_on_malloc=0"});
#endif
  command.insert(command.end(), {MITE_BINARY, "sweep", sweep_data("lossy_sweep.json"), "--out", out, "-j", "1", "--quiet"});
  const auto r = run_process(command);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 MPI ranks"), std::string::npos) << r.out;
  EXPECT_EQ(sorted_lines(out + "/results.jsonl"), sorted_lines(reference("results.jsonl")));
  for (const char* file : {"results.jsonl", "summary.json", "summary.csv", "summary.html"})
    EXPECT_EQ(read_text_file(out + "/" + file), read_text_file(reference(file))) << file;
}
#endif

TEST_F(SweepRuns, AFinishedSweepIsNeitherOverwrittenNorResumedByAnotherAndResumingItRunsNothing) {
  const std::string out = make_temp_dir("sweep_again") + "/out";
  fs::copy(*reference_dir_, out, fs::copy_options::recursive);
  const auto again = run_process({MITE_BINARY, "sweep", sweep_data("lossy_sweep.json"), "--out", out});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("already holds a sweep"), std::string::npos) << again.err;
  const auto resumed = run_process({MITE_BINARY, "sweep", sweep_data("lossy_sweep.json"), "--out", out, "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("ran        0 runs"), std::string::npos) << resumed.out;
  EXPECT_EQ(read_text_file(out + "/results.jsonl"), read_text_file(reference("results.jsonl")));

  // Nor may a different sweep resume into it.
  const std::string other = make_temp_dir("sweep_other_file") + "/other.json";
  std::ofstream(other) << R"({"scenario": ")" << sweep_data("lossy_link.json")
                       << R"(", "axes": [{"pointer": "/robots/0/radio/loss_probability", "values": [0.1]}], "seeds": 3})";
  const auto r = run_process({MITE_BINARY, "sweep", other, "--out", out, "--resume"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("different sweep"), std::string::npos) << r.err;
  EXPECT_EQ(read_text_file(out + "/results.jsonl"), read_text_file(reference("results.jsonl")));
}

// A run whose simulation fails (exit 3) is a finished run: recorded once with its error, left
// out of the statistics, and the sweep still succeeds.
TEST(SweepFailures, SimulationFailureIsRecordedWithItsError) {
  const std::string dir = make_temp_dir("sweep_fail");
  std::ofstream(dir + "/sweep.json") << R"({"scenario": ")" << sweep_data("lossy_link.json")
                                     << R"(", "axes": [{"pointer": "/robots/0/linear_velocity_m_s", "values": [[0, 0, 0], [5000, 0, 0]]}],
                                         "metrics": ["/robots/0/energy/total_j"]})";
  const auto r = run_process({MITE_BINARY, "sweep", dir + "/sweep.json", "--out", dir + "/out", "-j", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("simulation failures: 1"), std::string::npos) << r.out;
  const auto lines = complete_lines(dir + "/out/results.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  const auto failed = nlohmann::json::parse(lines[1]);
  EXPECT_EQ(failed["exit_code"], 3);
  EXPECT_EQ(failed["status"], "simulation_failure");
  EXPECT_NE(failed["error"].get<std::string>().find("physics diverged"), std::string::npos) << lines[1];
  EXPECT_TRUE(failed["metrics"]["/robots/0/energy/total_j"].is_null());
  const auto summary = nlohmann::json::parse(read_text_file(dir + "/out/summary.json"));
  EXPECT_EQ(summary["runs"]["failed"], 1);
  EXPECT_EQ(summary["cells"][1]["ok"], 0);
  EXPECT_EQ(summary["cells"][1]["metrics"]["/robots/0/energy/total_j"]["n"], 0);
  EXPECT_EQ(summary["cells"][0]["metrics"]["/robots/0/energy/total_j"]["n"], 1);
}

// The progress line appears only on a terminal: `script` gives the sweep a pseudo-terminal.
TEST(SweepProgress, ShownOnATerminalUnlessQuiet) {
  ASSERT_TRUE(fs::exists("/usr/bin/script")) << "util-linux's script is needed to give the sweep a terminal";
  const std::string dir = make_temp_dir("sweep_tty");
  std::ofstream(dir + "/sweep.json") << R"({"scenario": ")" << sweep_data("lossy_link.json")
                                     << R"(", "axes": [{"pointer": "/robots/0/radio/loss_probability", "values": [0, 0.3]}]})";
  auto on_terminal = [&](const std::string& out, const std::string& extra) {
    const std::string command = std::string(MITE_BINARY) + " sweep " + dir + "/sweep.json --out " + dir + "/" + out + extra;
    return run_process({"/usr/bin/script", "-qec", command, "/dev/null"});
  };
  const auto shown = on_terminal("shown", "");
  ASSERT_EQ(shown.exit_code, 0) << shown.out << shown.err;
  EXPECT_NE(shown.out.find("/2 runs"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("runs/s, ETA"), std::string::npos) << shown.out;
  const auto quiet = on_terminal("quiet", " --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.out << quiet.err;
  EXPECT_EQ(quiet.out.find("runs/s, ETA"), std::string::npos) << quiet.out;
  EXPECT_NE(quiet.out.find("ran        2 runs"), std::string::npos) << quiet.out;
}

}  // namespace
}  // namespace mite::testing
