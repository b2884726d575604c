#pragma once
// Test imagery with exact ground truth: a pinhole camera inside a box room whose six walls carry
// a procedural texture of random grey rectangles, ray-cast per pixel. Used by the navigation
// tests and benchmarks instead of the renderer, so they stay independent of render/.
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "autonomy/navigate/pinhole_camera.hpp"
#include "autonomy/navigate/trajectory.hpp"
#include "autonomy/navigate/visual_odometry.hpp"
#include "sim/random.hpp"

namespace mite::navigate::testing {

struct RoomParams {
  // Axis-aligned walls in camera-0 coordinates (x right, y down, z forward), metres.
  double x_min = -3.0, x_max = 3.0;
  double y_min = -2.0, y_max = 1.2;
  double z_min = -5.0, z_max = 14.0;
  double texels_per_metre = 60.0;
  int texture_size = 1024;
  int rectangles = 2500;
  std::uint64_t seed = 7;
  int supersampling = 2;  // rays per pixel side
};

class SyntheticRoom {
 public:
  explicit SyntheticRoom(const RoomParams& params = {});

  // The 8-bit greyscale image seen by `camera` at camera-to-world pose `pose`.
  cv::Mat render(const Pose& pose, const PinholeIntrinsics& camera, cv::Size size) const;
  // The wall point seen through pixel (u, v) (pixel centres at integer coordinates).
  Eigen::Vector3d cast(const Pose& pose, const PinholeIntrinsics& camera, double u, double v) const;
  // Pixel of a world point, if it is in front of the camera.
  static std::optional<cv::Point2d> project(const Pose& pose, const PinholeIntrinsics& camera, const Eigen::Vector3d& world);

 private:
  double shade(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  double texture(double u, double v) const;

  RoomParams params_;
  cv::Mat texture_;  // CV_32F in [0, 255]
};

// The camera intrinsics used by the tests: 128 x 128, 90-ish degree field of view.
PinholeIntrinsics test_camera(cv::Size size = {128, 128});

// The VO settings the ray-cast tests run: FAST with Dynamic Thresholding sized for 128 x 128
// (120-300 keypoints from threshold 20), a 15 x 15 LK window, re-detection below 60 tracks.
VoParams test_vo_params(cv::Size size = {128, 128});

// A pose from yaw (about the camera's y axis, radians) and position.
Pose pose_from_yaw(double yaw, const Eigen::Vector3d& position);

// A trajectory of `frames` poses moving forward at `step` metres per frame while yawing by
// `yaw_rate` radians per frame, with a small sideways sway.
Trajectory forward_trajectory(int frames, double step, double yaw_rate);

// Adds i.i.d. Gaussian noise (sigma in grey levels) drawn from `stream`, saturating to [0, 255].
cv::Mat add_gaussian_noise(const cv::Mat& image, double sigma, sim::RandomStream& stream);

}  // namespace mite::navigate::testing
