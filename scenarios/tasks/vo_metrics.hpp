#pragma once
// What a visual-odometry run reports, shared by a scenario's VO tasks (runner.cpp) and
// `mite vo` on a KITTI sequence (kitti_vo/): its work as priced compute, and its accuracy
// against the true camera poses.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/navigate/op_counts.hpp"
#include "autonomy/navigate/trajectory.hpp"
#include "energy/usage.hpp"

namespace mite::scenarios {

double path_length(const navigate::Trajectory& t);

// trajectory_*.csv (docs/REPORT.md): frame, time_s, truth and estimate camera positions in the
// first frame's optical frame (x right, y down, z forward: what VO estimates and the errors
// compare; truth NaN when `truth` is empty). Given the true first camera pose in the world
// (`world_from_first`), also the same positions in world axes (z up, so x and y are the ground
// plane): the truth, the raw estimate placed by that pose, and the estimate after the
// similarity alignment ATE uses (empty with fewer than two frames).
std::string vo_trajectory_csv(const std::vector<double>& times_s, const navigate::Trajectory& truth,
                              const navigate::Trajectory& estimate, const Eigen::Isometry3d* world_from_first = nullptr);

// The report's "work_per_frame" object for `total` summed over `frames` (> 0) frames.
nlohmann::json vo_work_per_frame_json(const navigate::VoStepWork& total, std::int64_t frames);

// Adds "errors", "ate" and "relative" (KITTI's relative error over sub-sequences of 10 %, ...,
// 80 % of the path; null for a path of length 0) to `row` when there are at least two frames.
void add_vo_accuracy_json(nlohmann::json& row, const navigate::Trajectory& estimate, const navigate::Trajectory& truth);

}  // namespace mite::scenarios
