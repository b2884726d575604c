// Visual odometry as a task in the world: one estimate per camera frame, errors against the
// camera's true motion, its work charged (on board) or its frames sent (offloaded).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "autonomy/navigate/kitti_io.hpp"
#include "autonomy/navigate/trajectory_metrics.hpp"
#include "render/image.hpp"
#include "render/image_codecs.hpp"
#include "sim/state_hash.hpp"

#include "scenarios/config/load.hpp"
#include "scenarios/run/runner.hpp"
#include "tests/support/process.hpp"

using namespace mite::scenarios;
using nlohmann::json;

namespace {
const std::string kExample = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/visual_odometry.json";

std::pair<json, std::string> run_vo(const std::vector<std::string>& sets = {}) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  const auto config = load_scenario_file(kExample, options);
  RunOptions run;
  run.out_dir = mite::testing::make_temp_dir("vo") + "/out";
  return {run_scenario(config, run).report, run.out_dir};
}
}  // namespace

TEST(NavigationRun, OneEstimatePerFrameAndBoundedError) {
  const auto [report, dir] = run_vo();
  const json& robot = report["robots"][0];
  const json& nav = robot["navigation"][0];
  EXPECT_EQ(nav["detector"], "fast_dt");
  EXPECT_EQ(nav["frames"], robot["camera"]["frames"]);
  const std::string csv = mite::testing::read_text_file(dir + "/" + nav["trajectory_csv"].get<std::string>());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), nav["frames"].get<int>() + 1);  // header + one line a frame
  EXPECT_NEAR(nav["path_length_m"].get<double>(), 2.0, 0.1);
  // Measured 0.015 m after the similarity alignment on this 2 m path (0.057 m before the walls
  // carried a texture coarse enough to show at 128 x 128; docs/RESULTS.md).
  EXPECT_LT(nav["ate"]["rmse_m"].get<double>(), 0.05);
  EXPECT_GT(nav["pose_updates"].get<int>(), nav["frames"].get<int>() * 9 / 10);
  // The work was charged to the robot as compute/vo, MACs and comparisons.
  bool macs = false, comparisons = false;
  for (const auto& c : robot["energy"]["components"]) {
    if (c["component"] != "vo") continue;
    macs = macs || c["unit"] == "mac_fp32";
    comparisons = comparisons || c["unit"] == "comparison";
  }
  EXPECT_TRUE(macs);
  EXPECT_TRUE(comparisons);
}

TEST(NavigationRun, OffloadingSendsEveryFrame) {
  const auto [report, dir] = run_vo({"/robots/0/tasks/0/placement=\"offload\""});
  const json& robot = report["robots"][0];
  const json& task = robot["tasks"][0];
  EXPECT_EQ(task["offloaded"], task["invocations"]);
  // A 128x128 8-bit frame x10 overhead at 1 nJ/bit: 1.31072 mJ each.
  for (const auto& c : robot["energy"]["components"])
    if (c["component"] == "tx") {
      EXPECT_NEAR(c["joules"].get<double>(), task["invocations"].get<double>() * 1.31072e-3, 1e-12);
    }
  EXPECT_GT(task["latency_s"]["mean"].get<double>(), 1.31072);
  // The poses are the same whoever computes them, but the robot has them later: the frames of
  // the last 1.3 s are still in flight at the end, so their estimate is the last pose delivered.
  const auto [onboard, onboard_dir] = run_vo();
  const json& offloaded_nav = robot["navigation"][0];
  const json& onboard_nav = onboard["robots"][0]["navigation"][0];
  const auto delivered = offloaded_nav["poses_delivered"].get<std::int64_t>();
  const auto frames = offloaded_nav["frames"].get<std::int64_t>();
  EXPECT_EQ(offloaded_nav["poses_lost"], 0);
  EXPECT_EQ(task["delivered"], delivered);
  EXPECT_LT(delivered, onboard_nav["poses_delivered"].get<std::int64_t>());
  EXPECT_NEAR(static_cast<double>(frames - delivered), 1.31072 * 30, 1.5);  // 30 frames a second
  // frame, time_s, truth x y z, then the estimate's x y z (in the first frame's optical frame).
  const auto estimate_of = [](const std::string& line) {
    std::size_t at = 0;
    for (int comma = 0; comma < 5; ++comma) at = line.find(',', at) + 1;
    std::size_t end = at;
    for (int comma = 0; comma < 3; ++comma) end = line.find(',', end + 1);
    return line.substr(at, end == std::string::npos ? std::string::npos : end - at);
  };
  std::ifstream offloaded_csv(dir + "/" + offloaded_nav["trajectory_csv"].get<std::string>());
  std::ifstream onboard_csv(onboard_dir + "/" + onboard_nav["trajectory_csv"].get<std::string>());
  // The last three columns, the estimate after ATE's alignment, depend on the whole estimate
  // (the stale poses at the end included), so they are left out of the frame-by-frame check.
  const auto before_alignment = [](const std::string& line) {
    std::size_t at = line.size();
    for (int comma = 0; comma < 3; ++comma) at = line.rfind(',', at - 1);
    return line.substr(0, at);
  };
  std::string a, b, last_delivered;
  for (std::int64_t frame = -1; std::getline(offloaded_csv, a) && std::getline(onboard_csv, b); ++frame) {
    if (frame < delivered) {
      EXPECT_EQ(before_alignment(a), before_alignment(b)) << "frame " << frame;  // the header, and every frame whose pose arrived
      last_delivered = estimate_of(a);
    } else {
      EXPECT_EQ(estimate_of(a), last_delivered) << "frame " << frame;
    }
  }
}

// The translation scale from the robot's own IMU, dead-reckoned from its state at the first
// frame, instead of the camera's true motion.
TEST(NavigationRun, ScaleFromTheRobotsImu) {
  const std::vector<std::string> with_imu = {"/robots/0/imu/enabled=true"};
  auto sets = [&](std::vector<std::string> more) {
    more.insert(more.begin(), with_imu.begin(), with_imu.end());
    return more;
  };
  const auto [truth_scaled, d0] = run_vo(with_imu);
  const auto [imu_scaled, d1] = run_vo(sets({"/robots/0/tasks/0/scale_source=\"imu\""}));
  const auto [ideal_imu, d2] = run_vo(sets({"/robots/0/tasks/0/scale_source=\"imu\"", "/robots/0/imu/accel_noise_density_m_s2_rt_hz=0",
                                            "/robots/0/imu/gyro_noise_density_rad_s_rt_hz=0", "/robots/0/imu/accel_bias_walk_m_s3_rt_hz=0",
                                            "/robots/0/imu/gyro_bias_walk_rad_s2_rt_hz=0"}));
  const json& t = truth_scaled["robots"][0]["navigation"][0];
  const json& i = imu_scaled["robots"][0]["navigation"][0];
  const json& ideal = ideal_imu["robots"][0]["navigation"][0];
  EXPECT_EQ(t["scale_source"], "truth");
  EXPECT_EQ(i["scale_source"], "imu");
  // The IMU was used: the estimates differ from the truth-scaled one ...
  EXPECT_NE(i["errors"], t["errors"]);
  EXPECT_NE(ideal["errors"], t["errors"]);
  // ... and over this 4 s path they are as good: the similarity alignment's scale stays near 1
  // (measured ATE 0.015 m truth-scaled, 0.016 m with the datasheet IMU).
  for (const json* nav : {&i, &ideal}) {
    EXPECT_LT((*nav)["ate"]["rmse_m"].get<double>(), 0.05);
    EXPECT_NEAR((*nav)["ate"]["scale"].get<double>(), t["ate"]["scale"].get<double>(), 0.05);
  }
  // Dead reckoning is charged to the VO task: 52 MACs per IMU sample after the first frame.
  auto vo_macs = [](const json& report) {
    for (const auto& c : report["robots"][0]["energy"]["components"])
      if (c["component"] == "vo" && c["unit"] == "mac_fp32") return c["count"].get<std::int64_t>();
    return std::int64_t{-1};
  };
  const std::int64_t extra = vo_macs(imu_scaled) - vo_macs(truth_scaled);
  EXPECT_EQ(extra % 52, 0);
  EXPECT_NEAR(static_cast<double>(extra / 52), 4.0 * 500.0, 2.0);  // 500 Hz over the 4 s between first and last frame
  // Without an IMU the source is refused, naming the key.
  const auto r = mite::testing::run_process({MITE_BINARY, "validate", kExample, "--set", "/robots/0/tasks/0/scale_source=\"imu\""});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/robots/0/tasks/0/scale_source: \"imu\" needs the robot's IMU"), std::string::npos) << r.err;
}

TEST(NavigationRun, BadVisualOdometryInputIsRefusedWithItsPath) {
  const std::pair<const char*, const char*> cases[] = {
      {"/robots/0/tasks/0/detector=\"harris\"", "/robots/0/tasks/0/detector: expected one of \"fast\", \"fast_dt\", \"slipd\""},
      {"/robots/0/tasks/0/detector=\"slipd\"", "/robots/0/tasks/0/slipd_mask: missing"},
      {"/robots/0/tasks/0/slipd_mask=\"none.txt\"", "/robots/0/tasks/0/slipd_mask: "},
      {"/robots/0/tasks/0/dynamic_threshold={\"up_rate\": 0.5}", "/robots/0/tasks/0/dynamic_threshold/up_rate: expected a number in (1, 10]"},
      {"/robots/0/camera/enabled=false", "/robots/0/tasks/0/kind: visual_odometry needs a camera"},
      {"/robots/0/tasks/0/klt={\"max_error\": -1}", "/robots/0/tasks/0/klt/max_error: expected a number in [0, 255]"},
      {"/robots/0/tasks/0/scale_source=\"ground_plane\"",
       "/robots/0/tasks/0/scale_source: \"ground_plane\" needs the robot's state estimate, which its mission task keeps"},
  };
  for (const auto& [set, expected] : cases) {
    std::vector<std::string> argv = {MITE_BINARY, "validate", kExample, "--set", set};
    if (std::string(set).find("slipd_mask") != std::string::npos) {
      argv.push_back("--set");
      argv.push_back("/robots/0/tasks/0/detector=\"slipd\"");
    }
    const auto r = mite::testing::run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find(expected), std::string::npos) << set << "\n" << r.err;
  }
}

// /outputs/kitti: the run's frames and true camera poses in KITTI layout, read back by the KITTI
// reader exactly as the run saw them.
TEST(NavigationRun, KittiExportReadsBackAsTheRunSawIt) {
  const auto [report, dir] = run_vo({"/duration_s=0.5", "/outputs/kitti=true", "/outputs/frames=100"});
  const json& robot = report["robots"][0];
  const int frames = robot["camera"]["frames"].get<int>();
  ASSERT_GT(frames, 10);
  const auto sequence = mite::navigate::read_kitti_sequence(dir + "/kitti/rig", 0);
  ASSERT_EQ(sequence.image_files.size(), static_cast<std::size_t>(frames));
  ASSERT_EQ(sequence.poses.size(), static_cast<std::size_t>(frames));
  ASSERT_EQ(sequence.times.size(), static_cast<std::size_t>(frames));
  // Calibration: the camera's intrinsics (128x128, 90 degrees: fx = fy = 64, c = 63.5).
  const auto camera = sequence.calibration.camera0();
  EXPECT_DOUBLE_EQ(camera.fx, 64.0);
  EXPECT_DOUBLE_EQ(camera.fy, 64.0);
  EXPECT_DOUBLE_EQ(camera.cx, 63.5);
  EXPECT_DOUBLE_EQ(camera.cy, 63.5);
  // Times: the camera's 30 Hz exposures from t = 0.
  EXPECT_DOUBLE_EQ(sequence.times[0], 0.0);
  EXPECT_NEAR(sequence.times[3], 0.1, 1e-9);
  // Poses: the ground truth the VO task was scored against (its trajectory CSV), from identity.
  EXPECT_TRUE(sequence.poses[0].isApprox(mite::navigate::Pose::Identity(), 1e-15));
  std::istringstream csv(mite::testing::read_text_file(dir + "/" + robot["navigation"][0]["trajectory_csv"].get<std::string>()));
  std::string line;
  std::getline(csv, line);
  for (int i = 0; i < frames; ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
    const auto& t = sequence.poses[static_cast<std::size_t>(i)].translation();
    EXPECT_NEAR(t.x(), values[2], 1e-12);
    EXPECT_NEAR(t.y(), values[3], 1e-12);
    EXPECT_NEAR(t.z(), values[4], 1e-12);
  }
  // The rig drives forward: along the optical z axis.
  EXPECT_GT(sequence.poses.back().translation().z(), 0.1);
  // Images: the noisy frames, pixel for pixel (the --frames PNGs, and the last frame's hash).
  for (int i : {0, frames / 2, frames - 1}) {
    const cv::Mat kitti = mite::navigate::load_kitti_image(sequence, static_cast<std::size_t>(i));
    char name[32];
    std::snprintf(name, sizeof name, "/frames/rig/%06d.png", i);
    const cv::Mat frame = mite::render::imread_file(dir + name, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(frame.empty());
    EXPECT_EQ(cv::norm(kitti, frame, cv::NORM_INF), 0.0) << i;
  }
  const cv::Mat last = mite::navigate::load_kitti_image(sequence, static_cast<std::size_t>(frames - 1));
  mite::render::Image image;
  image.width = last.cols;
  image.height = last.rows;
  image.pixels.assign(last.data, last.data + last.total());
  EXPECT_EQ(mite::sim::hex64(mite::render::frame_hash(image)), robot["camera"]["last_frame_hash"].get<std::string>());
  EXPECT_FALSE(std::filesystem::exists(dir + "/.kitti.tmp"));
}

// /outputs/kitti also holds each VO task's estimate in KITTI's pose format (results/TASK/00.txt,
// named in the report): the translations of the trajectory CSV, and rotations whose KITTI
// relative error, computed from the two files alone, is the report's.
TEST(NavigationRun, KittiExportHoldsEachVoTasksEstimate) {
  // A processor fast enough that each pose reaches the robot long before the next frame, and a
  // run that ends after the last frame's result (frame 15 at 0.5 s): the estimate the robot holds
  // and the one VO produced are the same.
  const auto [report, dir] = run_vo({"/duration_s=0.51", "/outputs/kitti=true", "/robots/0/processor/macs_per_second=1e11",
                                     "/robots/0/processor/elementwise_ops_per_second=1e11"});
  const json& nav = report["robots"][0]["navigation"][0];
  ASSERT_EQ(nav["poses_delivered"], nav["frames"]);
  ASSERT_EQ(nav["kitti_estimate"], "kitti/rig/results/" + nav["task"].get<std::string>() + "/00.txt");
  ASSERT_EQ(nav["kitti_ground_truth"], "kitti/rig/poses/00.txt");
  const auto estimate = mite::navigate::read_kitti_poses(dir + "/" + nav["kitti_estimate"].get<std::string>());
  const auto truth = mite::navigate::read_kitti_poses(dir + "/" + nav["kitti_ground_truth"].get<std::string>());
  ASSERT_EQ(estimate.size(), static_cast<std::size_t>(nav["frames"].get<int>()));
  ASSERT_EQ(truth.size(), estimate.size());
  EXPECT_TRUE(estimate[0].isApprox(mite::navigate::Pose::Identity(), 1e-15));
  std::istringstream csv(mite::testing::read_text_file(dir + "/" + nav["trajectory_csv"].get<std::string>()));
  std::string line;
  std::getline(csv, line);
  for (const auto& pose : estimate) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
    EXPECT_NEAR(pose.translation().x(), values[5], 1e-12);
    EXPECT_NEAR(pose.translation().y(), values[6], 1e-12);
    EXPECT_NEAR(pose.translation().z(), values[7], 1e-12);
  }
  mite::navigate::RelativeErrorParams rel;
  rel.lengths.clear();
  for (int k = 1; k <= 8; ++k) rel.lengths.push_back(0.1 * k * nav["path_length_m"].get<double>());
  rel.step = 1;
  const auto r = mite::navigate::kitti_relative_error(estimate, truth, rel);
  EXPECT_NEAR(r.rotation_deg_per_m, nav["relative"]["rotation_deg_per_m"].get<double>(), 1e-9);
  EXPECT_NEAR(r.translation_percent, nav["relative"]["translation_percent"].get<double>(), 1e-9);
  EXPECT_GT(r.segments, 0);
}

TEST(NavigationRun, NoKittiFolderUnlessAsked) {
  const auto [report, dir] = run_vo({"/duration_s=0.2"});
  EXPECT_FALSE(std::filesystem::exists(dir + "/kitti"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/.kitti.tmp"));
}

// A mask file of the wrong size, or a KITTI switch that is not a boolean: refused before the run
// with the JSON path and the file, exit 2, no output folder.
TEST(NavigationRun, WrongSizeMaskAndBadKittiSwitchAreRefusedAndNothingIsWritten) {
  const std::string dir = mite::testing::make_temp_dir("vo-bad");
  const std::string mask = dir + "/mask.txt";
  {
    std::ofstream out(mask);
    out << "mite-slipd-mask 1\npatch_size 7\nleak 0.01\n";
    for (int i = 0; i < 48; ++i) out << (i == 0 ? "1" : " 0");  // 48 of the 49 weights
    out << "\n";
  }
  const std::string out_dir = dir + "/out";
  auto r = mite::testing::run_process({MITE_BINARY, "run", kExample, "--out", out_dir, "--set", "/robots/0/tasks/0/detector=\"slipd\"",
                                       "--set", "/robots/0/tasks/0/slipd_mask=\"" + mask + "\""});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // Named by its resolved path (docs/SCENARIOS.md, "Files a scenario names").
  EXPECT_NE(r.err.find("/robots/0/tasks/0/slipd_mask: " + std::filesystem::canonical(mask).string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wrong mask size: expected 49 weights"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out_dir));
  r = mite::testing::run_process({MITE_BINARY, "run", kExample, "--out", out_dir, "--set", "/outputs/kitti=\"yes\""});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/outputs/kitti: expected true or false, got \"yes\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out_dir));
}

// The paper's three sequences (easy / medium / hard) as three rendered paths in one world:
// scenarios/experiments/trajectories/nav_easy.json and nav_hard.json beside the medium
// scenarios/examples/visual_odometry.json (docs/RESULTS.md, Navigation). They must validate,
// differ from the medium one only in the rig's path (and the SLIPD mask their sweeps may
// select), be ordered by how much they turn, and run to a 2 m path with a pose every frame.
TEST(NavigationRun, TheThreeTrajectoriesDifferOnlyInTheirPathAndAreOrderedByTurning) {
  const std::string dir = std::string(MITE_SOURCE_DIR) + "/scenarios/experiments/trajectories";
  const json medium = json::parse(mite::testing::read_text_file(kExample));
  // The largest heading change between consecutive waypoints, per second of path (deg/s).
  const auto max_turn_rate = [](const json& scenario) {
    const json& w = scenario["robots"][0]["waypoints"];
    double rate = 0.0;
    for (std::size_t i = 1; i < w.size(); ++i) {
      const double dt = w[i]["t_s"].get<double>() - w[i - 1]["t_s"].get<double>();
      rate = std::max(rate, std::abs(w[i]["yaw_deg"].get<double>() - w[i - 1]["yaw_deg"].get<double>()) / dt);
    }
    return rate;
  };
  std::map<std::string, double> rates{{"medium", max_turn_rate(medium)}};
  for (const std::string name : {"easy", "hard"}) {
    const std::string path = dir + "/nav_" + name + ".json";
    SCOPED_TRACE(path);
    ASSERT_NO_THROW(load_scenario_file(path));
    json doc = json::parse(mite::testing::read_text_file(path));
    rates[name] = max_turn_rate(doc);
    EXPECT_NE(doc["robots"][0]["waypoints"], medium["robots"][0]["waypoints"]);
    EXPECT_EQ(doc["robots"][0]["tasks"][0]["slipd_mask"], "../../../models/slipd-visual-odometry/mask.txt");
    doc["name"] = medium["name"];
    doc["robots"][0]["waypoints"] = medium["robots"][0]["waypoints"];
    doc["robots"][0]["tasks"][0].erase("slipd_mask");
    EXPECT_EQ(doc, medium) << "only the name, the path and the mask may differ from " << kExample;

    // The mask loads (the sweeps select "slipd" on this scenario) and the run covers the path.
    const auto r = mite::testing::run_process({MITE_BINARY, "validate", path, "--set", "/robots/0/tasks/0/detector=\"slipd\""});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    RunOptions run;
    run.out_dir = mite::testing::make_temp_dir("vo-" + name) + "/out";
    const json report = run_scenario(load_scenario_file(path), run).report;
    const json& nav = report["robots"][0]["navigation"][0];
    EXPECT_NEAR(nav["path_length_m"].get<double>(), 2.0, 0.05);
    EXPECT_EQ(nav["frames"], 121);
    EXPECT_GT(nav["pose_updates"].get<int>(), 108);
  }
  // Easy is mostly straight, medium turns gently (10 deg over 2 s), hard turns 90 deg in 0.5 s.
  EXPECT_LT(rates["easy"], 2.0);
  EXPECT_LT(rates["easy"], rates["medium"]);
  EXPECT_GT(rates["hard"], 20 * rates["medium"]);
  // Each trajectory has its static- and dynamic-noise sweeps (validated with every other
  // experiment sweep file in tests/sweep/sweep_commands_test.cpp).
  for (const std::string name : {"easy", "hard"}) {
    for (const std::string kind : {"static", "dynamic"}) {
      const std::string sweep = std::string(MITE_SOURCE_DIR) + "/scenarios/experiments/nav_" + name + "_" + kind + "_noise.json";
      ASSERT_TRUE(std::filesystem::exists(sweep)) << sweep;
      EXPECT_EQ(json::parse(mite::testing::read_text_file(sweep))["scenario"], "trajectories/nav_" + name + ".json") << sweep;
    }
  }
}
