// The /robots/*/control key: "script" (the default) or "mission"; in mission control a rig
// needs no waypoints and a quadrotor takes no command.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenarios/config/load.hpp"

namespace mite::scenarios {
namespace {

using ::testing::HasSubstr;

std::string scenario(const std::string& robot) {
  return R"({"name": "t", "duration_s": 1, "physics": {"solver_iterations": 50}, "robots": [)" + robot + "]}";
}

// The problems of a scenario that must be refused, joined.
std::string refusal(const std::string& robot) {
  try {
    load_scenario_text(scenario(robot), "t.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ControlConfig, DefaultsToScriptAndReadsMission) {
  const ScenarioConfig scripted = load_scenario_text(scenario(R"({"kind": "walker"})"), "t.json");
  EXPECT_EQ(scripted.robots[0].control, ControlMode::script);
  const ScenarioConfig walker = load_scenario_text(scenario(R"({"kind": "walker", "control": "mission"})"), "t.json");
  EXPECT_EQ(walker.robots[0].control, ControlMode::mission);
  const ScenarioConfig quad = load_scenario_text(scenario(R"({"kind": "quadrotor", "control": "mission", "position_m": [0, 0, 0.4]})"), "t.json");
  EXPECT_EQ(quad.robots[0].control, ControlMode::mission);
}

TEST(ControlConfig, AMissionRigStartsAtItsPositionWithoutWaypoints) {
  const ScenarioConfig c =
      load_scenario_text(scenario(R"({"kind": "rig", "control": "mission", "position_m": [1, 2, 0.3], "yaw_deg": 90})"), "t.json");
  const RobotConfig& rig = c.robots[0];
  ASSERT_TRUE(rig.rig.start.has_value());
  EXPECT_EQ(rig.rig.start->position, Eigen::Vector3d(1, 2, 0.3));
  EXPECT_NEAR(rig.rig.start->orientation.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))), 0.0, 1e-12);
  EXPECT_TRUE(rig.rig.path.waypoints.empty());
}

TEST(ControlConfig, BadValuesAndKeysThatDoNotFitTheControlAreRefusedByPath) {
  EXPECT_THAT(refusal(R"({"kind": "walker", "control": "missoin"})"), HasSubstr("/robots/0/control"));
  EXPECT_THAT(refusal(R"({"kind": "walker", "control": "missoin"})"), HasSubstr("mission"));  // did you mean
  EXPECT_THAT(refusal(R"({"kind": "rig"})"),
              HasSubstr("/robots/0/waypoints: expected at least one waypoint {t_s, position_m, yaw_deg} (or \"control\": \"mission\""));
  const std::string with_path = refusal(R"({"kind": "rig", "control": "mission", "waypoints": [{"t_s": 0}]})");
  EXPECT_THAT(with_path, HasSubstr("/robots/0/waypoints: a rig with \"control\": \"mission\""));
  EXPECT_THAT(with_path, ::testing::Not(HasSubstr("unknown key")));
  EXPECT_THAT(refusal(R"({"kind": "quadrotor", "control": "mission", "command": {"mode": "position"}})"),
              HasSubstr("/robots/0/command: a quadrotor with \"control\": \"mission\""));
  // A scripted rig takes no start position (its path starts it), and a plain body has no control.
  EXPECT_THAT(refusal(R"({"kind": "rig", "waypoints": [{"t_s": 0}], "position_m": [0, 0, 1]})"), HasSubstr("/robots/0/position_m"));
  EXPECT_THAT(refusal(R"({"kind": "body", "control": "mission"})"), HasSubstr("/robots/0/control"));
}

}  // namespace
}  // namespace mite::scenarios
