// Signals during `mite run` (docs/RELIABILITY.md "Interruption"): SIGINT, SIGTERM and SIGHUP
// stop the run between events with exit code 128 + the signal (130, 143, 129) and write
// nothing. A new output directory is removed again, with no temporary file (the trace being
// written) left behind, so the next run into it is accepted; one holding an earlier run of the
// same scenario keeps that run's files byte for byte. A SIGKILL leaves the run's staging folder,
// which the next run removes. The run is the full one-hour soak scenario, which is still running
// when the signal comes.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;
const std::string kSoak = std::string(MITE_SOURCE_DIR) + "/scenarios/experiments/soak.json";

// Whether the run has opened its trace in `out`: OUT/.mite-run.PID/trace.jsonl, its staging
// folder (or, before the staging folder, OUT/.trace.jsonl.tmpPID).
bool trace_being_written(const std::string& out) {
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return false;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".trace.jsonl.tmp", 0) == 0) return true;
    if (name.rfind(".mite-run.", 0) == 0 && fs::exists(e.path() / "trace.jsonl", ec)) return true;
  }
  return false;
}

// Waits until the run has opened its trace in `out` (it is simulating by then).
void wait_until_running(const std::string& out) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!trace_being_written(out)) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the run never started writing its trace";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
}

int interrupt(const std::vector<std::string>& args, const std::string& out, int signal_number, std::string* err) {
  const auto p = start_mite(args);
  wait_until_running(out);
  ::kill(p.pid, signal_number);
  const int code = wait_exit_code(p);
  *err = read_text_file(p.err_path);
  return code;
}

std::map<std::string, std::string> files_of(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = read_text_file(e.path().string());
  return files;
}

// A short run of the soak scenario (without the scout's VO, whose ATE over a few frames with no
// pose update yet is not a number: see docs/RELIABILITY.md).
ProcessResult short_soak_run(const std::string& out) {
  return run_process({MITE_BINARY, "run", kSoak, "--out", out, "--trace", "--set", "/duration_s=2", "--set", "/robots/3/tasks=[]"});
}

struct StopSignal {
  int number;
  const char* name;
};

class RunStopSignal : public ::testing::TestWithParam<StopSignal> {};

TEST_P(RunStopSignal, WritesNothingRemovesTheNewOutputDirectoryAndTheNextRunIsAccepted) {
  const std::string out = make_temp_dir("stop") + "/out";
  std::string err;
  const int code = interrupt({"run", kSoak, "--out", out, "--trace"}, out, GetParam().number, &err);
  EXPECT_EQ(code, 128 + GetParam().number) << err;
  EXPECT_NE(err.find("interrupted at t = "), std::string::npos) << err;
  EXPECT_NE(err.find("nothing written (" + std::string(GetParam().name) + ")"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out)) << "an interrupted run left its output directory";
  const auto next = short_soak_run(out);
  EXPECT_EQ(next.exit_code, 0) << next.err;
}

TEST_P(RunStopSignal, KeepsAnEarlierRunsFilesIntact) {
  const std::string out = make_temp_dir("stop") + "/out";
  const auto first = short_soak_run(out);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto before = files_of(out);
  ASSERT_TRUE(before.count("report.json"));
  ASSERT_TRUE(before.count("trace.jsonl"));

  std::string err;
  const int code = interrupt({"run", kSoak, "--out", out, "--trace"}, out, GetParam().number, &err);
  EXPECT_EQ(code, 128 + GetParam().number) << err;
  const auto after = files_of(out);
  EXPECT_EQ(after.size(), before.size()) << "files were added or removed";
  for (const auto& [name, bytes] : before) EXPECT_TRUE(after.count(name) && after.at(name) == bytes) << name << " changed";
}

INSTANTIATE_TEST_SUITE_P(Signals, RunStopSignal,
                         ::testing::Values(StopSignal{SIGINT, "SIGINT"}, StopSignal{SIGTERM, "SIGTERM"}, StopSignal{SIGHUP, "SIGHUP"}),
                         [](const auto& info) { return std::string(info.param.name); });

// SIGKILL cannot be caught: the run's staging folder stays. The next run removes it (its
// process is gone) and is not refused, and the folder then holds that run's files only.
TEST(RunKilled, TheNextRunRemovesTheKilledRunsStagingFolder) {
  const std::string out = make_temp_dir("sigkill") + "/out";
  const auto p = start_mite({"run", kSoak, "--out", out, "--trace"});
  wait_until_running(out);
  ::kill(p.pid, SIGKILL);
  ASSERT_EQ(wait_exit_code(p), 128 + SIGKILL);
  std::size_t debris = 0;
  for (const auto& e : fs::directory_iterator(out)) debris += e.path().filename().string()[0] == '.';
  ASSERT_GT(debris, 0u) << "a killed run is expected to leave its temporary files";

  const auto next = short_soak_run(out);
  ASSERT_EQ(next.exit_code, 0) << next.err;
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << "left behind: " << e.path();
  EXPECT_TRUE(fs::exists(out + "/report.json"));
}

// Two runs into one folder at once: the second is refused (exit 2), naming the first's PID, and
// the first is not disturbed.
TEST(RunKilled, ARunningMiteWritingIntoTheFolderIsNamedAndNotDisturbed) {
  const std::string out = make_temp_dir("busy") + "/out";
  const auto p = start_mite({"run", kSoak, "--out", out, "--trace"});
  wait_until_running(out);
  const auto second = short_soak_run(out);
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_NE(second.err.find("mite process " + std::to_string(p.pid) + " is writing into it"), std::string::npos) << second.err;
  EXPECT_TRUE(trace_being_written(out)) << "the second run removed the first one's files";
  ::kill(p.pid, SIGINT);
  EXPECT_EQ(wait_exit_code(p), 130);
  EXPECT_FALSE(fs::exists(out));
}

// A link at a temporary name is never a running mite's file (mite writes regular files and its
// staging folder, never links): even when the name's PID is a mite running elsewhere, as it can
// be for links planted at the next PIDs while other tests start mite (a CI failure of
// OutputFolder.LinksPlantedAtTheTemporaryNamesDoNotRedirectTheReport), the link is removed and
// the run goes on.
TEST(RunKilled, ALinkNamedAfterAMiteRunningElsewhereIsRemovedNotTakenForItsWriting) {
  const std::string root = make_temp_dir("busy_link");
  const auto p = start_mite({"run", kSoak, "--out", root + "/elsewhere", "--trace"});
  wait_until_running(root + "/elsewhere");
  const std::string out = root + "/out";
  fs::create_directories(out);
  std::ofstream(root + "/victim.txt") << "not mite's";
  fs::create_symlink(root + "/victim.txt", out + "/.report.json.tmp" + std::to_string(p.pid));
  const auto next = short_soak_run(out);
  EXPECT_EQ(next.exit_code, 0) << next.err;
  EXPECT_FALSE(fs::exists(fs::symlink_status(out + "/.report.json.tmp" + std::to_string(p.pid))));
  EXPECT_EQ(read_text_file(root + "/victim.txt"), "not mite's");
  ::kill(p.pid, SIGINT);
  EXPECT_EQ(wait_exit_code(p), 130);
}

}  // namespace
}  // namespace mite::testing
