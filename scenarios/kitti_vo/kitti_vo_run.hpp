#pragma once
// One `mite vo` run: every frame of the chosen range read, noised (the camera's noise models,
// streams "kitti/camera/noise" and "kitti/camera/fixed_pattern" under the config's seed), fed to
// navigate::vo_step with the scale from the ground-truth poses, and its work and pixel reads
// counted. Nothing here is written to disk.
#include <cstdint>
#include <functional>
#include <vector>

#include "autonomy/navigate/visual_odometry.hpp"
#include "scenarios/kitti_vo/kitti_vo_config.hpp"

namespace mite::scenarios {

struct KittiVoResult {
  navigate::Trajectory estimate;  // camera-to-world, the first frame's camera = identity
  navigate::Trajectory truth;     // the same frames' ground truth re-based on the first; empty without poses
  std::vector<double> times;      // s, from times.txt (frame index x 0.1 s when it is absent)
  navigate::VoStepWork work;      // summed over the frames
  std::int64_t pixels_read = 0;
  std::int64_t pose_updates = 0, tracked = 0, detected = 0, redetections = 0;
  std::vector<double> noise_sigma;  // the read-noise sigma of each frame (the random walk's value)
};

// `on_frame(done, total)` after each frame, for a progress line.
KittiVoResult run_kitti_vo(const KittiVoConfig& config, const std::function<void(std::size_t, std::size_t)>& on_frame = {});

}  // namespace mite::scenarios
