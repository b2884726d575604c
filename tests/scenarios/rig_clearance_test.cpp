// A scripted rig follows its path exactly, through whatever is on it (robots/rig.hpp); only a
// commanded rig stops at obstacles. So a scripted example path that crosses an obstacle runs a
// camera through it. This test samples every millisecond of every scripted rig's path in
// scenarios/examples against the obstacles and names the rigs whose box sinks into one: the
// known ones below, kept as they are because their golden hashes are (explore_scripted's first
// leg, (-0.5, -0.5) to (1.6, 0) in 3 s, cuts the crate's corner by 11 mm at 2.35 s, as does
// explore_offload's, the same path). A new example, or a changed path, that crosses an obstacle
// fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "robots/waypoint_path.hpp"
#include "scenarios/config/load.hpp"
#include "sim/world.hpp"

namespace mite::scenarios {
namespace {

TEST(RigClearance, OnlyTheKnownScriptedExampleRigsCrossAnObstacle) {
  const std::set<std::string> known = {"explore_scripted.json/scout", "explore_offload.json/scout", "explore_swarm.json/scout_4",
                                       "explore_swarm.json/scout_5", "explore_swarm.json/scout_8", "explore_swarm.json/scout_9"};
  std::set<std::string> crossing;
  int rigs = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(MITE_SOURCE_DIR) + "/scenarios/examples")) {
    if (e.path().extension() != ".json") continue;
    const ScenarioConfig config = load_scenario_file(e.path().string());
    sim::World world(config.physics);
    for (const auto& o : config.obstacles) world.add_obstacle(o);
    for (const RobotConfig& robot : config.robots) {
      if (robot.kind != "rig" || robot.rig.start) continue;
      ++rigs;
      sim::Shape box;
      box.kind = sim::ShapeKind::box;
      box.size = robot.rig.body_size_m;
      double deepest = 0.0;
      sim::Time at = 0;
      for (sim::Time t = 0; t <= config.duration; t += sim::kMillisecond) {
        const robots::PathSample s = robots::path_at(robot.rig.path, t);
        const double d = world.obstacle_penetration_m(box, {s.position_m, s.orientation});
        if (d > deepest) deepest = d, at = t;
      }
      const std::string name = e.path().filename().string() + "/" + robot.name;
      if (deepest == 0.0) continue;
      crossing.insert(name);
      EXPECT_TRUE(known.count(name)) << name << ": " << deepest << " m into an obstacle at " << sim::to_seconds(at) << " s";
    }
  }
  EXPECT_EQ(crossing, known) << "a known crossing is gone: remove it from the list";
  EXPECT_GE(rigs, 3);
}

}  // namespace
}  // namespace mite::scenarios
