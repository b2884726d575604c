// Output folders (docs/RELIABILITY.md "Output folders", issue 20 points 1 and 9): a link
// planted at mite's predictable temporary names never redirects an output; a rerun leaves only
// its own files (no trace.jsonl of an earlier --trace run, no CSV of a robot that is gone);
// other files and mite's temporary names that are not exactly its own are left alone.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "scenarios/run/output_dir.hpp"
#include "tests/support/process.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;
const std::string kExamples = std::string(MITE_SOURCE_DIR) + "/scenarios/examples";

std::set<std::string> names_in(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// The PIDs the next processes will most likely get: the last one given, and a few thousand
// after it (tests running beside this one take some).
std::pair<long, long> next_pids() {
  long last = 0;
  std::ifstream("/proc/sys/kernel/ns_last_pid") >> last;
  return {last + 1, last + 4000};
}

// A victim file outside the output folder, and links to it at every name `temp_name(pid)` a
// process about to start could use.
template <typename Name>
void plant_links(const std::string& dir, const std::string& victim, Name temp_name) {
  const auto [first, last] = next_pids();
  for (long pid = first; pid <= last; ++pid) fs::create_symlink(victim, fs::path(dir) / temp_name(pid));
}

TEST(OutputFolder, LinksPlantedAtTheTemporaryNamesDoNotRedirectTheReport) {
  const std::string root = make_temp_dir("plant");
  const std::string out = root + "/out", victim = root + "/victim.txt";
  ASSERT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out}).exit_code, 0);
  std::ofstream(victim) << "not mite's";
  plant_links(out, victim, [](long pid) { return ".report.json.tmp" + std::to_string(pid); });
  plant_links(out, victim, [](long pid) { return ".energy_block.csv.tmp" + std::to_string(pid); });

  const auto r = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text_file(victim), "not mite's") << "an output was written through a planted link";
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out + "/report.json")));
  EXPECT_NE(read_text_file(out + "/report.json").find("\"trace_hash\""), std::string::npos);
}

TEST(OutputFolder, LinksPlantedBesideARenderedFrameDoNotRedirectIt) {
  const std::string root = make_temp_dir("plant_png");
  const std::string victim = root + "/victim.txt";
  std::ofstream(victim) << "not mite's";
  // Where the noisy frame and its clean twin are staged: ".f.png.tmpPID" (and, before
  // sim/output_file.hpp, ".f.png.tmpPID.png").
  for (const std::string name : {"f.png", "f-clean.png"}) {
    plant_links(root, victim, [&](long pid) { return "." + name + ".tmp" + std::to_string(pid); });
    plant_links(root, victim, [&](long pid) { return "." + name + ".tmp" + std::to_string(pid) + ".png"; });
  }
  const auto r = run_process({MITE_BINARY, "render", kExamples + "/camera_rig.json", "--at", "0.1", "--out", root + "/f.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text_file(victim), "not mite's") << "a frame was written through a planted link";
  EXPECT_EQ(read_text_file(root + "/f.png").substr(1, 3), "PNG");
}

TEST(OutputFolder, ARerunWithoutTraceLeavesNoOldTrace) {
  const std::string out = make_temp_dir("stale") + "/out";
  ASSERT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out, "--trace"}).exit_code, 0);
  ASSERT_TRUE(fs::exists(out + "/trace.jsonl"));
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(names_in(out), (std::set<std::string>{"report.json", "report.html", "energy_block.csv"}));
}

TEST(OutputFolder, ARerunWithOtherRobotsLeavesNoCsvOfTheOldOnesAndKeepsOtherFiles) {
  const std::string out = make_temp_dir("stale") + "/out";
  ASSERT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out}).exit_code, 0);
  std::ofstream(out + "/notes.txt") << "mine";
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out, "--set", "/robots/0/name=\"puck\""});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(names_in(out), (std::set<std::string>{"report.json", "report.html", "energy_puck.csv", "notes.txt"}));
  EXPECT_EQ(read_text_file(out + "/notes.txt"), "mine");
  // Another scenario with --force replaces the run's files, and still leaves the others.
  ASSERT_EQ(run_process({MITE_BINARY, "run", kExamples + "/tumble.json", "--out", out, "--force"}).exit_code, 0);
  for (const auto& name : names_in(out))
    EXPECT_TRUE(name == "notes.txt" || name == "report.json" || name == "report.html" || name.rfind("energy_", 0) == 0) << name;
  EXPECT_FALSE(fs::exists(out + "/energy_puck.csv"));
}

TEST(OutputFolder, OnlyMitesOwnDebrisOfDeadProcessesIsRemoved) {
  const std::string out = make_temp_dir("debris") + "/out";
  ASSERT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out}).exit_code, 0);
  // A PID no process has: beyond pid_max.
  long pid_max = 0;
  std::ifstream("/proc/sys/kernel/pid_max") >> pid_max;
  const std::string dead = std::to_string(pid_max + 1);
  fs::create_directories(out + "/.mite-run." + dead + "/frames");
  fs::create_directories(out + "/.mite-old." + dead);
  std::ofstream(out + "/.trace.jsonl.tmp" + dead) << "half a trace";
  // Names that only look like mite's: kept.
  const std::set<std::string> kept = {".trace.jsonl.tmp" + dead + "x", ".mite-run.0", ".mite-run.", ".tmp" + dead, ".notes.tmp"};
  for (const auto& name : kept) std::ofstream(out + "/" + name) << "someone's";
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> expected = kept;
  expected.insert({"report.json", "report.html", "energy_block.csv"});
  EXPECT_EQ(names_in(out), expected);
}

TEST(OutputFolder, TemporaryNamesAreRecognisedExactly) {
  using scenarios::temp_name_pid;
  EXPECT_EQ(temp_name_pid(".report.json.tmp123"), 123);
  EXPECT_EQ(temp_name_pid(".x.tmp7"), 7);
  EXPECT_EQ(temp_name_pid(".mite-run.42"), 42);
  EXPECT_EQ(temp_name_pid(".mite-old.42"), 42);
  for (const char* name : {"report.json", ".tmp12", "..tmp12", ".x.tmp", ".x.tmp012", ".x.tmp12a", ".x.tmp-1", ".x.tmp1234567890",
                           ".mite-run.", ".mite-run.0", ".mite-run.12.png", "x.tmp12", ".x.tmp12.png"})
    EXPECT_FALSE(temp_name_pid(name)) << name;
  using scenarios::run_output_name;
  for (const char* name : {"report.json", "report.html", "trace.jsonl", "frames", "kitti", "energy_a.csv", "trajectory_a_vo.csv"})
    EXPECT_TRUE(run_output_name(name)) << name;
  for (const char* name : {"notes.txt", "energy_.csv", "energy_a.txt", "run.log", "report.json.bak", "Frames"})
    EXPECT_FALSE(run_output_name(name)) << name;
}

}  // namespace
}  // namespace mite::testing
