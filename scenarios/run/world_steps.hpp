#pragma once
// The world's pieces of a run that the event loop (runner.cpp) and `mite render`'s snapshot
// (snapshot.cpp) both use: one physics step, the scene as a robot's camera sees it, and where
// that camera is.
#include <string>

#include <Eigen/Geometry>

#include "scenarios/config/config.hpp"
#include "scenarios/run/run_state.hpp"

namespace mite::scenarios {

bool has_camera(const ScenarioConfig& config);

// The scene as `viewer`'s camera sees it now.
void compose(RunState& run, const RobotRun& viewer);

// World from camera body of `robot`'s camera now.
Eigen::Isometry3d camera_pose(const RunState& run, const RobotRun& robot);

// One physics step; on divergence the run stops there with `failure` set.
bool step_world(RunState& run, std::string& failure);

}  // namespace mite::scenarios
