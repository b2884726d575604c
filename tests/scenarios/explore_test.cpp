// The exploration mission, shortened (on the rig, offloaded, and flown by a quadrotor): every
// section of the report is there and consistent.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;
using nlohmann::json;

TEST(Explore, AShortenedMissionReportsConsistentSections) {
  for (const char* scenario : {"explore_scripted.json", "explore_offload.json", "explore_quadrotor.json"}) {
    const std::string out = mite::testing::make_temp_dir("explore") + "/out";
    const auto r = run_process({MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/" + scenario, "--out", out,
                                "--set", "/duration_s=3"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* line : {"where it went:", "what it saw:", "what it cost:", "battery:", "report.html"})
      EXPECT_NE(r.out.find(line), std::string::npos) << scenario << ": summary lacks " << line << "\n" << r.out;
    const json report = json::parse(read_text_file(out + "/report.json"));
    EXPECT_DOUBLE_EQ(report["sim_time_s"].get<double>(), 3.0);
    for (const auto& robot : report["robots"]) {
      // Energy: the categories and the components both add up to the total.
      double by_category = 0, by_component = 0;
      for (const auto& [k, v] : robot["energy"]["by_category"].items()) by_category += v.get<double>();
      for (const auto& c : robot["energy"]["components"]) by_component += c["joules"].get<double>();
      const double total = robot["energy"]["total_j"].get<double>();
      EXPECT_NEAR(by_category, total, 1e-12 * (1 + total));
      EXPECT_NEAR(by_component, total, 1e-12 * (1 + total));
      // The robot's sensors are on the bill: the camera per pixel read, the IMU (the MPU-9250's
      // 8 mW) for every second the robot was alive.
      const auto component = [&](const std::string& name) {
        for (const auto& c : robot["energy"]["components"])
          if (c["component"] == name) return c;
        return json();
      };
      const json camera = component("camera"), imu = component("imu");
      ASSERT_FALSE(camera.is_null()) << scenario << ": no camera in " << robot["energy"].dump();
      ASSERT_FALSE(imu.is_null()) << scenario << ": no IMU in " << robot["energy"].dump();
      EXPECT_EQ(camera["category"], "sensing");
      EXPECT_EQ(imu["category"], "sensing");
      EXPECT_NEAR(imu["joules"].get<double>(), 0.008 * 3.0, 1e-12);
      // Navigation: one estimate per camera frame, in the report and in the CSV.
      const auto frames = robot["camera"]["frames"].get<std::int64_t>();
      ASSERT_EQ(robot["navigation"].size(), 1u);
      EXPECT_EQ(robot["navigation"][0]["frames"].get<std::int64_t>(), frames);
      const std::string csv = read_text_file(out + "/" + robot["navigation"][0]["trajectory_csv"].get<std::string>());
      EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), frames + 1);
      // Classification: an accuracy, and a confusion matrix that adds up.
      const json& c = robot["classification"][0];
      EXPECT_GE(c["accuracy"].get<double>(), 0.0);
      EXPECT_LE(c["accuracy"].get<double>(), 1.0);
      std::int64_t cells = 0;
      for (const auto& row : c["confusion"])
        for (const auto& v : row) cells += v.get<std::int64_t>();
      EXPECT_EQ(cells, c["frames_classified"].get<std::int64_t>());
      // Both placements are priced for every task, whichever ran.
      for (const auto& t : robot["tasks"]) {
        EXPECT_GT(t["energy_j"]["onboard"].get<double>(), 0.0) << t["name"];
        EXPECT_GT(t["energy_j"]["offload"].get<double>(), 0.0) << t["name"];
      }
      // Offloading goes over the radio to the base station, and the robot pays for the bits.
      if (std::string(scenario) == "explore_offload.json") {
        EXPECT_GT(robot["energy"]["by_category"]["radio"].get<double>(), 0.0);
      }
      // The quadrotor flies the mission on its rotors: their work, at the Crazyflie's drive-train
      // efficiency (0.13), is most of its bill (about 8 W in hover).
      if (std::string(scenario) == "explore_quadrotor.json") {
        EXPECT_EQ(robot["kind"], "quadrotor");
        EXPECT_GT(robot["energy"]["by_category"]["actuation"].get<double>(), 0.9 * total);
        EXPECT_NEAR(robot["energy"]["by_category"]["actuation"].get<double>() / 3.0, 8.0, 1.0);
      }
    }
    EXPECT_TRUE(std::filesystem::exists(out + "/report.html"));
  }
}

TEST(Explore, ProfileTimesEachStageWithoutChangingTheRun) {
  const std::string scenario = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore_scripted.json";
  auto run = [&](bool profile) {
    const std::string out = mite::testing::make_temp_dir("explore_profile") + "/out";
    std::vector<std::string> argv = {MITE_BINARY, "run", scenario, "--out", out, "--set", "/duration_s=2"};
    if (profile) argv.push_back("--profile");
    const auto r = run_process(argv);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("where the run's wall time went") != std::string::npos, profile) << r.out;
    return json::parse(read_text_file(out + "/report.json"));
  };
  const json plain = run(false), profiled = run(true);
  EXPECT_FALSE(plain.contains("profile"));
  EXPECT_EQ(plain["trace_hash"], profiled["trace_hash"]);
  EXPECT_EQ(plain["robots"], profiled["robots"]);
  const json& p = profiled["profile"];
  const double run_s = p["run_wall_s"].get<double>();
  EXPECT_DOUBLE_EQ(run_s, profiled["wall_time_s"].get<double>());
  const json& robot = profiled["robots"][0];
  const auto frames = robot["camera"]["frames"].get<std::int64_t>();
  std::map<std::string, std::int64_t> calls;
  double named_s = 0.0;
  for (const auto& s : p["stages"]) {
    calls[s["stage"].get<std::string>()] = s["calls"].get<std::int64_t>();
    EXPECT_GE(s["wall_s"].get<double>(), 0.0);
    named_s += s["wall_s"].get<double>();
  }
  EXPECT_EQ(calls.at("setup"), 1);
  EXPECT_EQ(calls.at("physics"), 2000);  // 2 s of 1 ms steps
  EXPECT_EQ(calls.at("camera"), frames);
  EXPECT_EQ(calls.at("visual_odometry"), frames);  // one VO task
  EXPECT_EQ(calls.at("label_pass"), frames);       // the coverage bound runs on every frame
  EXPECT_LE(calls.at("classifier"), frames);
  EXPECT_GE(calls.at("classifier"), robot["classification"][0]["frames_classified"].get<std::int64_t>());
  EXPECT_LE(named_s, run_s);
  EXPECT_NEAR(named_s + p["other_wall_s"].get<double>(), run_s, 1e-9);
}
