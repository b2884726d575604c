#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;

namespace {
const std::string kExamples = std::string(MITE_SOURCE_DIR) + "/scenarios/examples";
}

TEST(Cli, HelpListsTheCommandsAndExitsZero) {
  const auto r = run_process({MITE_BINARY, "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"run", "validate", "Exit codes"}) EXPECT_NE(r.out.find(word), std::string::npos) << word;
  const auto run_help = run_process({MITE_BINARY, "run", "--help"});
  EXPECT_EQ(run_help.exit_code, 0);
  for (const char* word : {"--out", "--seed", "--set", "--trace"}) EXPECT_NE(run_help.out.find(word), std::string::npos) << word;
}

TEST(Cli, VersionPrintsTheVersion) {
  const auto r = run_process({MITE_BINARY, "--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("mite ", 0), 0u) << r.out;
}

TEST(Cli, UnknownCommandOrOptionIsBadInput) {
  EXPECT_EQ(run_process({MITE_BINARY, "fly"}).exit_code, 2);
  EXPECT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--bogus"}).exit_code, 2);
  EXPECT_EQ(run_process({MITE_BINARY}).exit_code, 2);
}

TEST(Cli, RunWritesAReportWithProvenance) {
  const std::string out = mite::testing::make_temp_dir("cli") + "/run";
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out, "--trace", "--seed", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(out + "/report.json"), std::string::npos) << r.out;
  const auto report = nlohmann::json::parse(read_text_file(out + "/report.json"));
  EXPECT_EQ(report["schema"], "mite.report/1");
  EXPECT_EQ(report["seed"], 5);
  EXPECT_EQ(report["scenario"]["name"], "slide");
  EXPECT_EQ(report["scenario"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(report["trace_hash"].get<std::string>().size(), 16u);
  EXPECT_DOUBLE_EQ(report["sim_time_s"].get<double>(), 1.0);
  EXPECT_GT(report["events"].get<int>(), 1000);
  ASSERT_EQ(report["robots"].size(), 1u);
  EXPECT_EQ(report["robots"][0]["kind"], "body");
  // The block slides v^2 / (2 mu g) = 4 / 9.81 m and stops.
  EXPECT_NEAR(report["robots"][0]["final"]["position_m"][0].get<double>(), 4.0 / 9.81, 0.01);
  // trace.jsonl: one line per record, and no temporary files left behind.
  const std::string trace = read_text_file(out + "/trace.jsonl");
  EXPECT_EQ(static_cast<std::size_t>(std::count(trace.begin(), trace.end(), '\n')), report["trace_records"].get<std::size_t>());
  for (const auto& e : std::filesystem::directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary file left: " << e.path();
}

TEST(Cli, DivergenceIsASimulationFailureWithExitCodeThree) {
  const std::string out = mite::testing::make_temp_dir("cli") + "/diverge";
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/tumble.json", "--out", out, "--set",
                              "/physics/max_speed_m_s=0.5"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("physics diverged: body '"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/report.json"));
}

TEST(Cli, ValidateAcceptsEveryExample) {
  for (const auto& e : std::filesystem::directory_iterator(kExamples)) {
    if (e.path().extension() != ".json") continue;
    const auto r = run_process({MITE_BINARY, "validate", e.path().string()});
    EXPECT_EQ(r.exit_code, 0) << e.path() << "\n" << r.err;
  }
}

TEST(Cli, ModelsPrintsTheZooWithThePapersCounts) {
  const auto text = run_process({MITE_BINARY, "models"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("MicroBotNet x0.32"), std::string::npos);
  EXPECT_NE(text.out.find("932,886"), std::string::npos);
  const auto json = run_process({MITE_BINARY, "models", "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto table = nlohmann::json::parse(json.out);
  bool found = false;
  for (const auto& m : table["models"]) {
    if (m["model"] == "MicroBotNet x0.32" && m["input"]["channels"] == 3) {
      found = true;
      EXPECT_EQ(m["paper_macs"], 932886);
      EXPECT_EQ(m["parameters"], 236658);
      EXPECT_EQ(m["macs"], 782368);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Cli, RenderWritesTheNoisyAndTheCleanFrame) {
  const std::string dir = mite::testing::make_temp_dir("render");
  const auto r = run_process({MITE_BINARY, "render", kExamples + "/camera_rig.json", "--at", "1.5", "--out", dir + "/f.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/f.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/f-clean.png"));
  EXPECT_NE(read_text_file(dir + "/f.png"), read_text_file(dir + "/f-clean.png"));  // sigma 8 noise
  // Same time, same seed: the same bits.
  const auto again = run_process({MITE_BINARY, "render", kExamples + "/camera_rig.json", "--at", "1.5", "--out", dir + "/g.png"});
  ASSERT_EQ(again.exit_code, 0);
  EXPECT_EQ(read_text_file(dir + "/f.png"), read_text_file(dir + "/g.png"));
}

// OpenCV's imgcodecs (139 shared libraries) is loaded only when an image file is read or
// written; the dynamic loader's own log (LD_DEBUG=files) says which libraries a process opened.
TEST(Cli, ImageCodecsAreLoadedOnlyByCommandsThatTouchImageFiles) {
  const auto opened_codecs = [](const mite::testing::ProcessResult& r) {
    return r.err.find("libopencv_imgcodecs") != std::string::npos;
  };
  const auto version = run_process({"/usr/bin/env", "LD_DEBUG=files", MITE_BINARY, "--version"});
  ASSERT_EQ(version.exit_code, 0) << version.err;
  EXPECT_NE(version.err.find("libOSMesa"), std::string::npos) << "LD_DEBUG gave no library log";
  EXPECT_FALSE(opened_codecs(version));
  const std::string out = mite::testing::make_temp_dir("codecs");
  const auto plain = run_process({"/usr/bin/env", "LD_DEBUG=files", MITE_BINARY, "run", kExamples + "/camera_rig.json", "--out", out + "/plain"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_FALSE(opened_codecs(plain));
  const auto frames = run_process({"/usr/bin/env", "LD_DEBUG=files", MITE_BINARY, "run", kExamples + "/camera_rig.json", "--out",
                                   out + "/frames", "--frames", "1"});
  ASSERT_EQ(frames.exit_code, 0) << frames.err;
  EXPECT_TRUE(opened_codecs(frames));
  EXPECT_TRUE(std::filesystem::exists(out + "/frames/frames/rig/000000.png"));
}

TEST(Cli, RenderRefusesTimesPastTheEndAndScenariosWithoutACamera) {
  const std::string dir = mite::testing::make_temp_dir("render");
  const auto late = run_process({MITE_BINARY, "render", kExamples + "/camera_rig.json", "--at", "99", "--out", dir + "/f.png"});
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_NE(late.err.find("after the scenario's end"), std::string::npos) << late.err;
  const auto none = run_process({MITE_BINARY, "render", kExamples + "/slide.json", "--at", "0.5", "--out", dir + "/f.png"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no robot with a camera"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/f.png"));
}

TEST(Cli, FramesAreWrittenAsPngAndPaidForAsPixelReads) {
  const std::string out = mite::testing::make_temp_dir("frames") + "/run";
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/camera_rig.json", "--out", out, "--frames", "4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(out + "/frames/rig")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 4);
  const auto report = nlohmann::json::parse(read_text_file(out + "/report.json"));
  const auto& robot = report["robots"][0];
  const auto frames = robot["camera"]["frames"].get<std::int64_t>();
  EXPECT_EQ(frames, 4 * 30 + 1);  // 30 Hz from t = 0 to t = 4 s inclusive
  EXPECT_EQ(robot["camera"]["pixels_read"].get<std::int64_t>(), frames * 128 * 128);
  // 10 uJ per 128x128 frame read (Choy 2003).
  EXPECT_NEAR(robot["energy"]["by_category"]["sensing"].get<double>(), frames * 10e-6, 1e-15);
  EXPECT_NE(report["renderer"]["renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
}

TEST(Cli, AnotherScenariosOutputIsNotOverwrittenWithoutForce) {
  const std::string out = mite::testing::make_temp_dir("force") + "/run";
  ASSERT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out}).exit_code, 0);
  // The same scenario again: allowed.
  EXPECT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out}).exit_code, 0);
  const std::string before = read_text_file(out + "/report.json");
  // Another scenario: refused, nothing touched.
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/tumble.json", "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds the output of scenario \"slide\""), std::string::npos) << r.err;
  EXPECT_EQ(read_text_file(out + "/report.json"), before);
  EXPECT_EQ(run_process({MITE_BINARY, "run", kExamples + "/tumble.json", "--out", out, "--force"}).exit_code, 0);
  // A folder of other files is never a run's output.
  const std::string other = mite::testing::make_temp_dir("force");
  std::ofstream(other + "/notes.txt") << "keep me";
  EXPECT_EQ(run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", other}).exit_code, 2);
}

TEST(Cli, BadCameraInputIsRefusedWithItsPathOrFile) {
  const std::pair<const char*, const char*> cases[] = {
      {"/robots/0/camera/width=0", "/robots/0/camera/width: expected an integer in [1, 4096], got 0"},
      {"/robots/0/camera/height=5000", "/robots/0/camera/height: expected an integer in [1, 4096], got 5000"},
      {"/robots/0/camera/noise/gaussian_sigma=-1", "/robots/0/camera/noise/gaussian_sigma: expected a number in [0, 255], got -1"},
      {"/robots/0/camera/noise/random_walk={\"limit\": -5}", "/robots/0/camera/noise/random_walk/limit: expected a number in [0, 255], got -5"},
      {"/world/obstacles/0/appearance={\"texture_file\": \"missing.png\"}",
       "/world/obstacles/0/appearance/texture_file: no such file: missing.png (resolved against the scenario's folder to "},
      {"/robots/0/camera/horizontal_fov_deg=180", "/robots/0/camera/horizontal_fov_deg: expected a number in (0, 180), got 180"},
  };
  for (const auto& [set, expected] : cases) {
    const std::string out = mite::testing::make_temp_dir("camera") + "/out";
    const auto r = run_process({MITE_BINARY, "run", kExamples + "/camera_rig.json", "--out", out, "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find(expected), std::string::npos) << set << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// A bad training config is named once, with the JSON path of the problem, and nothing is trained.
TEST(Cli, BadTrainingConfigNamesTheFileOnceAndThePath) {
  const std::string dir = mite::testing::make_temp_dir("train_bad");
  const std::string config = dir + "/train.json";
  std::ofstream(config) << R"({"training": {"batch_sise": 64}, "output": ")" << dir << R"(/out"})";
  const auto r = run_process({MITE_BINARY, "train", config});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(config + ": /training/batch_sise: unknown key"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(config + ": " + config), std::string::npos) << "the file is named twice: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

// --expect-hash pins a trace hash from the command line: exit 0 when it matches, 4 (after
// writing everything) when it does not, 2 before running when it is not a trace hash.
TEST(Cli, ExpectHashPassesOnTheRunsHashAndFailsWithItsOwnExitCode) {
  const std::string dir = mite::testing::make_temp_dir("expect_hash");
  const auto first = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", dir + "/a", "--quiet"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string hash = nlohmann::json::parse(read_text_file(dir + "/a/report.json"))["trace_hash"].get<std::string>();
  ASSERT_EQ(hash.size(), 16u);

  std::string upper = hash;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const std::string& expected : {hash, upper}) {
    const auto same = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", dir + "/b", "--quiet", "--expect-hash", expected});
    EXPECT_EQ(same.exit_code, 0) << same.err;
    EXPECT_NE(same.out.find("trace hash matches --expect-hash"), std::string::npos) << same.out;
  }

  std::string other = hash;
  other[0] = hash[0] == '0' ? '1' : '0';
  const auto differ = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", dir + "/c", "--quiet", "--expect-hash", other});
  EXPECT_EQ(differ.exit_code, 4) << differ.err;
  EXPECT_NE(differ.err.find("trace hash " + hash + " differs from --expect-hash " + other), std::string::npos) << differ.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/c/report.json")) << "the run's outputs are written either way";

  for (const std::string& malformed : {hash.substr(1), hash + "0", "xyz" + hash.substr(3), std::string("")}) {
    const auto bad = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", dir + "/d", "--expect-hash", malformed});
    EXPECT_EQ(bad.exit_code, 2) << malformed << "\n" << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/d")) << "nothing runs for a malformed hash";
  }
  const auto bad = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", dir + "/d", "--expect-hash", "e529b832c1fb62fz"});
  EXPECT_NE(bad.err.find("--expect-hash e529b832c1fb62fz: expected a trace hash of 16 hex digits"), std::string::npos) << bad.err;
}

TEST(Cli, HelpListsTheResultsDifferExitCode) {
  const auto r = run_process({MITE_BINARY, "--help"});
  EXPECT_NE(r.out.find("4 results differ from"), std::string::npos) << r.out;
  EXPECT_NE(run_process({MITE_BINARY, "run", "--help"}).out.find("--expect-hash"), std::string::npos);
  EXPECT_NE(run_process({MITE_BINARY, "sweep", "--help"}).out.find("--expect-results"), std::string::npos);
}
