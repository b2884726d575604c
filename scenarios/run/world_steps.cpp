#include "scenarios/run/world_steps.hpp"

#include <algorithm>

#include "robots/camera_mount.hpp"
#include "scenarios/run/scene_builder.hpp"

namespace mite::scenarios {

bool has_camera(const ScenarioConfig& config) {
  return std::any_of(config.robots.begin(), config.robots.end(), [](const RobotConfig& r) { return r.camera.has_value(); });
}

void compose(RunState& run, const RobotRun& viewer) {
  const auto index = static_cast<std::size_t>(&viewer - run.robots.data());
  compose_scene(*run.static_scene, *run.config, *run.world, run.robot_bodies, index, run.scene);
}

Eigen::Isometry3d camera_pose(const RunState& run, const RobotRun& robot) {
  return robots::world_from_camera(run.world->body_state(robot.body).pose, robot.config->camera->mount);
}

bool step_world(RunState& run, std::string& failure) {
  try {
    run.world->step();
  } catch (const sim::PhysicsDivergence& e) {
    failure = e.what();
    run.scheduler.stop();
    return false;
  }
  return true;
}

}  // namespace mite::scenarios
