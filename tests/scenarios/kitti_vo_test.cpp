// `mite vo`: the VO pipeline on KITTI odometry sequences from disk. On a sequence mite exported
// with /outputs/kitti it reproduces the scenario's own VO estimate bit for bit (same frames,
// scales, parameters); on files in KITTI's own text notation it runs and scores; the camera noise
// models are drawn from named streams; malformed KITTI files are refused with file and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "autonomy/navigate/kitti_io.hpp"
#include "render/image.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "sim/random.hpp"
#include "tests/support/process.hpp"

using nlohmann::json;
using mite::testing::read_text_file;
using mite::testing::run_process;
namespace fs = std::filesystem;

namespace {

const std::string kExample = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/visual_odometry.json";

// The example scenario's VO task, run for `duration_s` with /outputs/kitti: its output folder.
// Its processor is made fast enough that each pose reaches the robot well before the next frame
// (a result's time does not change the pose), so a run that ends after its last frame's result
// holds every pose VO produced.
std::string exported_run(double duration_s) {
  mite::scenarios::LoadOptions options;
  options.overrides.push_back(mite::scenarios::parse_override("/duration_s=" + std::to_string(duration_s)));
  options.overrides.push_back(mite::scenarios::parse_override("/outputs/kitti=true"));
  options.overrides.push_back(mite::scenarios::parse_override("/robots/0/processor/macs_per_second=1e11"));
  options.overrides.push_back(mite::scenarios::parse_override("/robots/0/processor/elementwise_ops_per_second=1e11"));
  const auto config = mite::scenarios::load_scenario_file(kExample, options);
  mite::scenarios::RunOptions run;
  run.out_dir = mite::testing::make_temp_dir("kitti_vo_run") + "/out";
  mite::scenarios::run_scenario(config, run);
  return run.out_dir;
}

std::string write_config(const std::string& dir, const json& config) {
  const std::string path = dir + "/vo.json";
  std::ofstream(path) << config.dump(2);
  return path;
}

// The example's task keys (visual_odometry.json: FAST+DT, OpenCV's LK with a 21-pixel window).
json example_vo_keys() { return {{"detector", "fast_dt"}, {"klt", {{"tracker", "opencv"}, {"window", 21}}}}; }

json run_vo(const std::vector<std::string>& arguments, int expected_exit = 0) {
  std::vector<std::string> args = {MITE_BINARY, "vo"};
  args.insert(args.end(), arguments.begin(), arguments.end());
  const auto r = run_process(args);
  EXPECT_EQ(r.exit_code, expected_exit) << r.err;
  return json{{"out", r.out}, {"err", r.err}};
}

}  // namespace

TEST(KittiVo, ReproducesTheScenariosEstimateOnItsKittiExport) {
  // The run ends after the last frame's pose reached the robot (frame 15 at 0.5 s), so the
  // report's errors (over the poses the robot held) are over the poses VO produced, which
  // `mite vo` reproduces.
  const std::string run_dir = exported_run(0.51);
  const json run_report = json::parse(read_text_file(run_dir + "/report.json"));
  const json& nav = run_report["robots"][0]["navigation"][0];
  ASSERT_EQ(nav["poses_delivered"], nav["frames"]);
  const std::string dir = mite::testing::make_temp_dir("kitti_vo");
  const std::string config = write_config(dir, {{"sequence", run_dir + "/kitti/rig/sequences/00"},
                                                {"poses", run_dir + "/kitti/rig/poses/00.txt"},
                                                {"visual_odometry", example_vo_keys()}});
  run_vo({config, "--out", dir + "/out"});
  const json report = json::parse(read_text_file(dir + "/out/vo_report.json"));
  EXPECT_EQ(report["schema"], "mite.vo_report/1");
  EXPECT_EQ(report["frames"], nav["frames"]);
  EXPECT_EQ(report["resolution"], json::array({128, 128}));
  EXPECT_EQ(report["detector"], "fast_dt");
  EXPECT_TRUE(report["scored"].get<bool>());
  // The frames are already the noisy ones the robot saw, and no noise is added here: the same
  // estimate, pose for pose, and the same metrics and work.
  EXPECT_EQ(read_text_file(dir + "/out/results/00.txt"), read_text_file(run_dir + "/" + nav["kitti_estimate"].get<std::string>()));
  EXPECT_EQ(report["errors"], nav["errors"]);
  EXPECT_EQ(report["ate"], nav["ate"]);
  EXPECT_EQ(report["relative"], nav["relative"]);
  EXPECT_EQ(report["work_per_frame"], nav["work_per_frame"]);
  EXPECT_EQ(report["redetections"], nav["redetections"]);
  // Energy: a pixel read per pixel per frame, at the sequence's resolution.
  EXPECT_EQ(report["energy"]["pixels_read"], nav["frames"].get<int>() * 128 * 128);
  EXPECT_GT(report["energy"]["camera_j"].get<double>(), 0.0);
  EXPECT_GT(report["energy"]["compute_j"].get<double>(), 0.0);
  const std::string csv = read_text_file(dir + "/out/trajectory.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), nav["frames"].get<int>() + 1);
}

TEST(KittiVo, NoiseComesFromNamedStreamsUnderTheSeed) {
  const std::string run_dir = exported_run(0.4);
  const std::string dir = mite::testing::make_temp_dir("kitti_vo_noise");
  const std::string config = write_config(dir, {{"sequence", run_dir + "/kitti/rig/sequences/00"},
                                                {"poses", run_dir + "/kitti/rig/poses/00.txt"},
                                                {"visual_odometry", example_vo_keys()}});
  auto estimate = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {config, "--out", dir + "/" + name};
    args.insert(args.end(), extra.begin(), extra.end());
    run_vo(args);
    return read_text_file(dir + "/" + name + "/results/00.txt");
  };
  const std::string clean = estimate("clean", {});
  const std::string a = estimate("a", {"--set", "/noise/gaussian_sigma=20", "--seed", "3"});
  const std::string b = estimate("b", {"--set", "/noise/gaussian_sigma=20", "--seed", "3"});
  const std::string c = estimate("c", {"--set", "/noise/gaussian_sigma=20", "--seed", "4"});
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, clean);
  EXPECT_DOUBLE_EQ(json::parse(read_text_file(dir + "/a/vo_report.json"))["mean_noise_sigma"].get<double>(), 20.0);
  // The paper's random walk: sigma moves by -1, 0 or +1 a frame within [0, L].
  estimate("walk", {"--set", "/noise/random_walk/limit=30", "--set", "/noise/random_walk/initial_sigma=15"});
  const double walk = json::parse(read_text_file(dir + "/walk/vo_report.json"))["mean_noise_sigma"].get<double>();
  EXPECT_GT(walk, 0.0);
  EXPECT_LE(walk, 30.0);
  EXPECT_NE(walk, 15.0);
}

// Files written as KITTI writes them: calib.txt with P0..P3 and Tr in 12-digit scientific
// notation, times.txt and poses in 6-digit scientific notation (the first two pose lines are
// sequence 00's, the rest continue its motion), and small textured frames drifting right.
TEST(KittiVo, ReadsKittisOwnTextNotation) {
  const std::string dir = mite::testing::make_temp_dir("kitti_text");
  const fs::path seq = fs::path(dir) / "dataset" / "sequences" / "00";
  fs::create_directories(seq / "image_0");
  fs::create_directories(fs::path(dir) / "dataset" / "poses");
  std::ofstream(seq / "calib.txt")
      << "P0: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 0.000000000000e+00 0.000000000000e+00 "
         "7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 "
         "1.000000000000e+00 0.000000000000e+00\n"
         "P1: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.861448000000e+02 0.000000000000e+00 "
         "7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 "
         "1.000000000000e+00 0.000000000000e+00\n"
         "P2: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 4.538225000000e+01 0.000000000000e+00 "
         "7.188560000000e+02 1.852157000000e+02 -1.130887000000e-01 0.000000000000e+00 0.000000000000e+00 "
         "1.000000000000e+00 3.779761000000e-03\n"
         "P3: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.372877000000e+02 0.000000000000e+00 "
         "7.188560000000e+02 1.852157000000e+02 2.369057000000e+00 0.000000000000e+00 0.000000000000e+00 "
         "1.000000000000e+00 4.915215000000e-03\n"
         "Tr: 4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 -7.210626507497e-03 "
         "8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 9.999738645903e-01 4.859485810390e-04 "
         "-7.206933692422e-03 -2.921968648686e-01\n";
  std::ofstream(seq / "times.txt") << "0.000000e+00\n1.036614e-01\n2.072319e-01\n3.108183e-01\n4.143900e-01\n";
  std::ofstream(fs::path(dir) / "dataset" / "poses" / "00.txt")
      << "1.000000e+00 9.043680e-12 2.326809e-11 5.551115e-17 9.043683e-12 1.000000e+00 2.392370e-10 3.330669e-16 "
         "2.326810e-11 2.392370e-10 9.999999e-01 -4.440892e-16\n"
         "9.999978e-01 5.272628e-04 -2.066935e-03 -4.690294e-02 -5.296506e-04 9.999992e-01 -1.154865e-03 -2.839928e-02 "
         "2.066324e-03 1.155958e-03 9.999971e-01 8.586941e-01\n"
         "9.999910e-01 1.048972e-03 -4.131348e-03 -9.374345e-02 -1.058514e-03 9.999968e-01 -2.308104e-03 -5.676064e-02 "
         "4.128913e-03 2.312456e-03 9.999887e-01 1.716275e+00\n"
         "9.999796e-01 1.566466e-03 -6.198571e-03 -1.406429e-01 -1.587952e-03 9.999927e-01 -3.462706e-03 -8.515762e-02 "
         "6.193102e-03 3.472479e-03 9.999747e-01 2.574964e+00\n"
         "9.999637e-01 2.078471e-03 -8.263498e-03 -1.874858e-01 -2.116664e-03 9.999871e-01 -4.615826e-03 -1.135202e-01 "
         "8.253797e-03 4.633149e-03 9.999551e-01 3.432648e+00\n";
  // 1241x376 would make the test slow; a 320x96 crop of a textured plane does for the notation.
  mite::sim::RandomStream random(1, "test/kitti_text");
  cv::Mat world(96, 400, CV_8UC1);
  for (int y = 0; y < world.rows; ++y)
    for (int x = 0; x < world.cols; ++x) world.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(random.uniform_int(0, 255));
  for (int i = 0; i < 5; ++i) {
    const cv::Mat frame = world(cv::Rect(4 * i, 0, 320, 96)).clone();
    mite::render::Image image;
    image.width = frame.cols;
    image.height = frame.rows;
    image.pixels.assign(frame.data, frame.data + frame.total());
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    mite::render::write_png((seq / "image_0" / name).string(), image);
  }
  const std::string config = write_config(dir, {{"sequence", "dataset/sequences/00"}, {"poses", "dataset/poses/00.txt"},
                                                {"visual_odometry", {{"detector", "fast"}}}});
  run_vo({config, "--out", dir + "/out"});
  const json report = json::parse(read_text_file(dir + "/out/vo_report.json"));
  EXPECT_EQ(report["frames"], 5);
  EXPECT_EQ(report["resolution"], json::array({320, 96}));
  EXPECT_EQ(report["detector"], "fast");
  EXPECT_NEAR(report["path_length_m"].get<double>(), 3.439638, 1e-5);
  EXPECT_EQ(report["energy"]["pixels_read"], 5 * 320 * 96);
  EXPECT_TRUE(report.contains("errors"));
  const auto estimate = mite::navigate::read_kitti_poses(fs::path(dir) / "out" / "results" / "00.txt");
  EXPECT_EQ(estimate.size(), 5u);
}

TEST(KittiVo, MalformedKittiFilesAreRefusedWithFileAndLine) {
  const std::string run_dir = exported_run(0.2);
  const std::string seq = run_dir + "/kitti/rig/sequences/00";
  const std::string dir = mite::testing::make_temp_dir("kitti_vo_bad");
  struct Case {
    std::string name, content, expected;
  };
  const std::string good = read_text_file(run_dir + "/kitti/rig/poses/00.txt");
  const std::string first_line = good.substr(0, good.find('\n') + 1);
  const std::vector<Case> cases = {
      {"eleven.txt", first_line + "1 0 0 0 0 1 0 0 0 0 1\n", "eleven.txt:2"},
      {"word.txt", first_line + "1 0 0 0 0 1 0 0 0 0 1 x\n", "word.txt:2"},
      {"short.txt", first_line, "short.txt"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir + "/" + c.name) << c.content;
    const std::string config = write_config(dir, {{"sequence", seq}, {"poses", dir + "/" + c.name}});
    const json r = run_vo({config, "--out", dir + "/out"}, 2);
    EXPECT_NE(r["err"].get<std::string>().find(c.expected), std::string::npos) << r["err"];
    EXPECT_FALSE(fs::exists(dir + "/out")) << c.name;
  }
  // A calibration line that is not 12 numbers names calib.txt and its line.
  fs::copy(seq, dir + "/seq", fs::copy_options::recursive);
  std::ofstream(dir + "/seq/calib.txt") << "P0: 64 0 63.5 0 0 64 63.5 0 0 0 1\n";
  const json r = run_vo({write_config(dir, {{"sequence", dir + "/seq"}}), "--out", dir + "/out"}, 2);
  EXPECT_NE(r["err"].get<std::string>().find("calib.txt:1"), std::string::npos) << r["err"];
  // Keys are validated as in any scenario: an unknown key, an IMU scale source.
  const json unknown = run_vo({write_config(dir, {{"sequence", seq}, {"nosie", json::object()}}), "--out", dir + "/out"}, 2);
  EXPECT_NE(unknown["err"].get<std::string>().find("/nosie"), std::string::npos) << unknown["err"];
  const json imu = run_vo({write_config(dir, {{"sequence", seq}, {"visual_odometry", {{"scale_source", "imu"}}}}), "--out",
                           dir + "/out"}, 2);
  EXPECT_NE(imu["err"].get<std::string>().find("/visual_odometry/scale_source"), std::string::npos) << imu["err"];
}

// Sweepable like any scenario: `"command": "vo"`, axes over the config's keys, seeds over the noise.
TEST(KittiVo, SweepsRunItAsAnyScenario) {
  const std::string run_dir = exported_run(0.3);
  const std::string dir = mite::testing::make_temp_dir("kitti_vo_sweep");
  write_config(dir, {{"sequence", run_dir + "/kitti/rig/sequences/00"},
                     {"poses", run_dir + "/kitti/rig/poses/00.txt"},
                     {"visual_odometry", example_vo_keys()}});
  std::ofstream(dir + "/sweep.json") << json{{"name", "vo_sweep"}, {"command", "vo"}, {"scenario", "vo.json"},
                                             {"axes", {{{"pointer", "/noise/gaussian_sigma"}, {"values", {0, 20}}}}},
                                             {"seeds", 2},
                                             {"metrics", {"/errors/mse_m2", "/energy/total_j"}}}
                                            .dump();
  const auto r = run_process({MITE_BINARY, "sweep", dir + "/sweep.json", "--out", dir + "/sweep", "-j", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string results = read_text_file(dir + "/sweep/results.jsonl");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 4);
  const json summary = json::parse(read_text_file(dir + "/sweep/summary.json"));
  EXPECT_NE(summary.dump().find("/errors/mse_m2"), std::string::npos);
}

// The paper's scale (docs/RESULTS.md): three rendered 1241x376 sequences, easy / medium / hard
// as the paper's KITTI 03 / 06 / 00. They share the camera (KITTI's P0 at 10 Hz), the VO config
// and the sweeps, which differ only in the sequence they name; easy turns less than medium, and
// hard moves faster and turns by more than the camera's horizontal field of view within 2 s, so
// every tracked point leaves the image and the fixed re-detect rule fires (medium turns by less
// than a tenth of it in 2 s).
TEST(KittiScale, TheThreeSequencesShareCameraVoAndSweepsAndDifferInPath) {
  const std::string experiments = std::string(MITE_SOURCE_DIR) + "/scenarios/experiments/";
  const auto read = [&](const std::string& file) { return json::parse(read_text_file(experiments + file)); };
  struct PathFigures {
    double speed_m_s = 0.0, turn_rate_deg_s = 0.0, turn_in_2_s_deg = 0.0;
  };
  // From the waypoints the rig's spline passes through, up to the scenario's duration.
  const auto figures = [](const json& scenario) {
    const json& w = scenario["robots"][0]["waypoints"];
    const double end = scenario["duration_s"].get<double>();
    PathFigures f;
    for (std::size_t i = 1; i < w.size() && w[i - 1]["t_s"].get<double>() < end; ++i) {
      const double dt = w[i]["t_s"].get<double>() - w[i - 1]["t_s"].get<double>();
      const double dx = w[i]["position_m"][0].get<double>() - w[i - 1]["position_m"][0].get<double>();
      const double dy = w[i]["position_m"][1].get<double>() - w[i - 1]["position_m"][1].get<double>();
      f.speed_m_s = std::max(f.speed_m_s, std::hypot(dx, dy) / dt);
      f.turn_rate_deg_s = std::max(f.turn_rate_deg_s, std::abs(w[i]["yaw_deg"].get<double>() - w[i - 1]["yaw_deg"].get<double>()) / dt);
      for (std::size_t j = i; j < w.size() && w[j]["t_s"].get<double>() - w[i - 1]["t_s"].get<double>() <= 2.0; ++j) {
        f.turn_in_2_s_deg = std::max(f.turn_in_2_s_deg, std::abs(w[j]["yaw_deg"].get<double>() - w[i - 1]["yaw_deg"].get<double>()));
      }
    }
    return f;
  };
  const json medium = read("trajectories/kitti_scale_medium.json");
  const json& camera = medium["robots"][0]["camera"];
  EXPECT_EQ(camera["width"], 1241);
  EXPECT_EQ(camera["height"], 376);
  EXPECT_EQ(camera["rate_hz"], 10);
  EXPECT_EQ(camera["intrinsics"]["fx"], 718.856);
  const double horizontal_fov_deg =
      2.0 * std::atan(camera["intrinsics"]["cx"].get<double>() / camera["intrinsics"]["fx"].get<double>()) * 180.0 / std::numbers::pi;
  std::map<std::string, PathFigures> paths{{"medium", figures(medium)}};
  for (const std::string name : {"easy", "hard"}) {
    SCOPED_TRACE(name);
    const std::string trajectory = "trajectories/kitti_scale_" + name + ".json";
    ASSERT_NO_THROW(mite::scenarios::load_scenario_file(experiments + trajectory));
    const json doc = read(trajectory);
    EXPECT_EQ(doc["name"], "kitti_scale_" + name);
    EXPECT_EQ(doc["robots"][0]["camera"], camera);
    EXPECT_EQ(doc["outputs"], medium["outputs"]);
    paths[name] = figures(doc);

    json vo = read("kitti_scale/vo_" + name + ".json");
    EXPECT_EQ(vo["sequence"], "../../../out/kitti_scale_" + name + "/kitti/rig/sequences/00");
    EXPECT_EQ(vo["poses"], "../../../out/kitti_scale_" + name + "/kitti/rig/poses/00.txt");
    json medium_vo = read("kitti_scale/vo_medium.json");
    for (const char* key : {"sequence", "poses"}) vo.erase(key), medium_vo.erase(key);
    EXPECT_EQ(vo, medium_vo) << "the VO config may differ only in the sequence it reads";

    for (const std::string kind : {"static", "dynamic"}) {
      json sweep = read("kitti_scale_" + name + "_" + kind + "_noise.json");
      EXPECT_EQ(sweep["name"], "kitti_scale_" + name + "_" + kind + "_noise");
      EXPECT_EQ(sweep["scenario"], "kitti_scale/vo_" + name + ".json");
      json medium_sweep = read("kitti_scale_" + kind + "_noise.json");
      for (const char* key : {"name", "scenario"}) sweep.erase(key), medium_sweep.erase(key);
      EXPECT_EQ(sweep, medium_sweep) << kind << ": the sweep may differ only in its name and sequence";
    }
  }
  EXPECT_LT(paths["easy"].turn_rate_deg_s, paths["medium"].turn_rate_deg_s);
  EXPECT_GE(paths["hard"].speed_m_s, 2.0 * paths["medium"].speed_m_s);
  EXPECT_GT(paths["hard"].turn_in_2_s_deg, horizontal_fov_deg);
  EXPECT_LT(2.0 * paths["medium"].turn_rate_deg_s, 0.1 * horizontal_fov_deg);
}
