#include "scenarios/run/frame_outputs.hpp"

#include <cstdio>
#include <filesystem>

#include "render/image.hpp"

namespace mite::scenarios {

void write_frame_outputs(RunState& run, const RobotRun& robot) {
  if (robot.exposures < run.config->outputs.frames && !run.frames_dir.empty()) {
    char name[64];
    std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(robot.exposures));
    render::write_png(std::filesystem::path(run.frames_dir) / robot.config->name / name, robot.frame);
  }
  if (run.kitti)
    run.kitti->add_frame(static_cast<std::size_t>(&robot - run.robots.data()), run.scheduler.now(), robot.frame, robot.frame_pose);
}

}  // namespace mite::scenarios
