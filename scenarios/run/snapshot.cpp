#include "scenarios/run/snapshot.hpp"

#include <filesystem>

#include "render/image.hpp"
#include "render/renderer.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/run/priorities.hpp"
#include "scenarios/run/world_steps.hpp"

namespace mite::scenarios {

RunResult take_snapshot(RunState& run, const SnapshotRequest& request) {
  namespace fs = std::filesystem;
  RobotRun* robot = nullptr;
  for (auto& r : run.robots)
    if (r.config->camera && (request.robot.empty() || r.config->name == request.robot)) {
      robot = &r;
      break;
    }
  if (!robot)
    throw InputError({request.robot.empty() ? std::string("the scenario has no robot with a camera (/robots/*/camera)")
                                            : "robot \"" + request.robot + "\" has no camera or does not exist"});
  std::string failure;
  run.scheduler.every(run.config->physics.dt, run.config->physics.dt, [&] {
    const sim::Time step_start = run.world->time();
    for (auto& r : run.robots) r.model->apply_controls(step_start);
    if (!step_world(run, failure)) return;
    for (auto& r : run.robots) r.model->after_step();
  }, kPriorityPhysics);
  RunResult result;
  run.scheduler.schedule_at(request.at, [&] {
    compose(run, *robot);
    render::Image noisy, clean;
    render::expose(run.scene, robot->config->camera->config, *robot->camera, camera_pose(run, *robot), noisy, &clean);
    const fs::path png(request.png_path);
    const fs::path clean_png = png.parent_path() / (png.stem().string() + "-clean" + png.extension().string());
    for (const auto& [path, image] : {std::pair{png, &noisy}, std::pair{clean_png, &clean}}) {
      render::write_png(path, *image);  // whole, never through a link (sim/output_file.hpp)
      result.snapshot_files.push_back(path.string());
    }
    run.scheduler.stop();
  }, kPrioritySnapshot);
  run.scheduler.run_until(request.at);
  if (!failure.empty()) throw SimulationFailure(failure);
  return result;
}

}  // namespace mite::scenarios
