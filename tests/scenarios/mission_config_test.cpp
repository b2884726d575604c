// A mission's keys are checked before anything runs: each bad value below is refused by
// `mite run` with exit code 2, a message naming its JSON path, and no output folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/process.hpp"

using mite::testing::run_process;

TEST(MissionConfig, EveryBadMissionKeyIsRefusedWithItsPathAndWritesNothing) {
  const std::string scenario = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore.json";
  const std::string m = "/robots/0/tasks/2";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {m + "/targets=[\"Sock\"]", m + "/targets/0: \"Sock\" is not a class"},
      {m + "/targets=[\"Trouser\", \"Trouser\"]", m + "/targets/1: \"Trouser\" is listed twice"},
      {m + "/targets=[]", m + "/targets: expected at least one class name"},
      {m + "/home_m=[9, 9]", m + "/home_m: [9, 9] is outside the arena"},
      {m + "/cell_m=0", m + "/cell_m: expected a number in (0, 10]"},
      {m + "/cell_m=0.0001", m + "/cell_m: the arena would have"},
      {m + "/map=\"sonar\"", m + "/map: expected one of \"known\", \"bump\""},
      {m + "/state_source=\"guess\"", m + "/state_source: expected one of \"estimate\", \"truth\""},
      {m + "/arena/max_m=[-2, -2]", m + "/arena/max_m: expected above /arena/min_m"},
      {m + "/placement=\"offload\"", m + "/placement: a mission decides on board"},
      {m + "/finder/frames_to_confirm=0", m + "/finder/frames_to_confirm: expected an integer in [1, 1000]"},
      {m + "/return/margin=-1", m + "/return/margin: expected a number in [0, 100]"},
      {m + "/speed_m_s=0", m + "/speed_m_s: expected a number in (0, 100]"},
      {m + "/card_height_m=-0.2", m + "/card_height_m: expected a number in [0, 10]"},
      {m + "/estimator/velocity_gain=2", m + "/estimator/velocity_gain: expected a number in [0, 1]"},
      {m + "/bump/radius_m=0", m + "/bump/radius_m: expected a number in (0, 10]"},
      {m + "/homme_m=[0, 0]", m + "/homme_m: unknown key"},
      {m + "/swarm/sector=2", m + "/swarm/sector: expected below /swarm/sectors (1), got 2"},
      {"/robots/0/control=\"script\"", m + "/kind: the robot follows its script"},
      {"/robots/0/imu/enabled=false", m + "/state_source: \"estimate\" needs the robot's IMU"},
  };
  for (const auto& [set, expected] : cases) {
    const std::string out = mite::testing::make_temp_dir("mission_config") + "/out";
    const auto r = run_process({MITE_BINARY, "run", scenario, "--out", out, "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << set << ": expected\n  " << expected << "\ngot\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << set << ": output directory was created";
  }
}

// The ground-plane scale's keys, each bad value refused with its path (several --set at once:
// the keys need scale_source "ground_plane").
TEST(MissionConfig, EveryBadGroundPlaneKeyIsRefusedWithItsPathAndWritesNothing) {
  const std::string explore = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore.json";
  const std::string quadrotor = std::string(MITE_SOURCE_DIR) + "/scenarios/examples/explore_quadrotor_mission.json";
  const std::string vo = "/robots/0/tasks/0";
  const std::string ground = vo + "/scale_source=\"ground_plane\"";
  struct Case {
    std::string scenario;
    std::vector<std::string> sets;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {explore, {vo + "/ground_plane={\"band\": 0.1}"}, vo + "/ground_plane: only with scale_source \"ground_plane\" (it is \"truth\")"},
      {explore, {ground, vo + "/ground_plane/band=0"}, vo + "/ground_plane/band: expected a number in (0, 1]"},
      {explore, {ground, vo + "/ground_plane/min_depression_deg=90"}, vo + "/ground_plane/min_depression_deg: expected a number in (0, 90)"},
      {explore, {ground, vo + "/ground_plane/min_points=0"}, vo + "/ground_plane/min_points: expected an integer in [1, 100000]"},
      {explore, {ground, vo + "/ground_plane/smoothing=1"}, vo + "/ground_plane/smoothing: expected a number in [0, 1)"},
      {explore, {ground, vo + "/ground_plane/min_parallax_px=-1"}, vo + "/ground_plane/min_parallax_px: expected a number in [0, 1000]"},
      {explore, {ground, vo + "/ground_plane/camera_height_m=0"}, vo + "/ground_plane/camera_height_m: expected a number in (0, 10]"},
      {explore, {ground, vo + "/ground_plane/height_m=0.06"}, vo + "/ground_plane/height_m: unknown key"},
      {quadrotor, {ground, "/robots/0/altimeter/enabled=false"},
       vo + "/scale_source: \"ground_plane\" needs the camera's height above the floor: a quadrotor has it from an altimeter"},
  };
  for (const Case& c : cases) {
    const std::string out = mite::testing::make_temp_dir("mission_config") + "/out";
    std::vector<std::string> argv = {MITE_BINARY, "run", c.scenario, "--out", out};
    for (const std::string& s : c.sets) argv.insert(argv.end(), {"--set", s});
    const auto r = run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << c.sets.back() << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.sets.back() << ": expected\n  " << c.expected << "\ngot\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.sets.back() << ": output directory was created";
  }
}
