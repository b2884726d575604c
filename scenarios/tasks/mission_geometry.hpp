#pragma once
// The mission's conversions between the run's frames and the explore algorithms' plain data:
// an estimated body state to the camera's optical pose, the scenario's obstacles to ground
// footprints, the arena to a grid.
#include <vector>

#include <Eigen/Geometry>

#include "autonomy/estimate/state_estimator.hpp"
#include "autonomy/explore/coverage.hpp"
#include "autonomy/explore/grid_map.hpp"
#include "robots/camera_mount.hpp"
#include "scenarios/tasks/mission_config.hpp"

namespace mite::scenarios {

Eigen::Isometry3d world_from_body(const estimate::EstimatedState& state);
// World from the camera's optical frame (x right, y down, z forward), as explore:: takes it.
Eigen::Isometry3d world_from_optical(const Eigen::Isometry3d& world_from_body, const robots::CameraMount& mount);
// The body's heading on the ground plane (yaw of its +x axis).
double ground_yaw(const Eigen::Quaterniond& world_from_body);

// A ground robot (rig, walker) knows it moves on the flat floor: its estimate, held to the floor
// plane (the height it started at, level, no vertical velocity), keeps only x, y and heading.
// Without this a drift of the estimate's height would steer a kinematic rig into the ground.
estimate::EstimatedState on_floor(const estimate::EstimatedState& state, double floor_height_m);
Eigen::Isometry3d on_floor(const Eigen::Isometry3d& world_from_body, double floor_height_m);

explore::GroundCamera ground_camera(const MissionConfig& mission);
explore::GridSpec grid_spec(const MissionConfig& mission);
// Each obstacle's outline on the ground: boxes by their x-y extents and yaw, round shapes by
// their radius.
std::vector<explore::Footprint> obstacle_footprints(const std::vector<sim::ObstacleSpec>& obstacles);

}  // namespace mite::scenarios
