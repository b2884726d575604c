#pragma once
// Monocular visual odometry, one frame at a time (the classic KITTI mono pipeline):
// detect keypoints, track them into the next frame with pyramidal Lucas-Kanade, estimate the
// essential matrix with RANSAC, recover the relative pose, scale its unit translation by the
// distance travelled (from a scale source the caller chooses: ground-truth speed or the
// robot's odometry), re-detect when too few points survive, and chain the poses.
//
// Determinism: the essential matrix comes from OpenCV 4.6's USAC with its generator state set
// from EssentialRansacParams::seed on every call and parallelism off (the tests check that the
// result does not depend on cv::theRNG()); LK and recoverPose have no randomness, so the same
// frames and scales give bit-identical poses.
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/navigate/ground_plane.hpp"
#include "autonomy/navigate/keypoint_detector.hpp"
#include "autonomy/navigate/op_counts.hpp"
#include "autonomy/navigate/pinhole_camera.hpp"
#include "autonomy/navigate/trajectory.hpp"
#include "sim/problems.hpp"

namespace mite::navigate {

// Which pyramidal LK tracks the points: mite's (autonomy/navigate/pyramidal_lk.hpp: OpenCV's
// algorithm with exact integer window sums and every window row in SIMD chunks) or OpenCV
// 4.6's calcOpticalFlowPyrLK, whose float sums round differently; the experiments behind
// docs/RESULTS.md's navigation numbers pin OpenCV's.
enum class KltTracker { mite, opencv };

struct KltParams {
  KltTracker tracker = KltTracker::mite;
  // Square search window side, pixels; 0 picks it by detector (klt_window_for). With OpenCV's
  // tracker multiples of 8 are cheap: OpenCV 4.6's LK works on eight pixels of a window row at
  // a time and on the rest one by one, so 16 costs about half as much as 15 or 21
  // (bench/navigate_vo.cpp); mite's costs whole eight-pixel chunks for any side.
  int window = 0;
  int pyramid_levels = 3;   // levels above the full-resolution image (OpenCV's maxLevel)
  int max_iterations = 30;
  double epsilon = 0.01;
  // Drop a track whose final patch error (OpenCV's: mean absolute grey-level difference over
  // the window, 0-255) is above this; 0 keeps every track LK reports found. LK reports
  // success for patches it has pulled onto the wrong place (near ground under fast forward
  // motion, whose patches warp), and those tracks are what makes RANSAC slow and wrong.
  // The error has a floor set by the sensor noise (about 1.13 sigma), so a limit suits one
  // noise level: set it per scenario.
  double max_error = 0.0;

  sim::Problems validate() const;
};

// The window VO tracks with: KltParams::window, or when it is 0 the detector's own. FAST's
// corners track best with 16, SLIPD's keypoints with 24. Against OpenCV's 21 at 128x128
// (docs/RESULTS.md, "LK window"; 39 cells of 10 seeds per detector): 16 has a lower error by
// more than two standard errors in 8 cells for FAST and 6 for FAST+DT and a higher one in none;
// 24 for SLIPD+DT is lower in 10 and higher in 1. The other pairings lose (24 for FAST+DT is
// higher in 9 cells, 16 for SLIPD+DT in 16).
int klt_window_for(const KltParams& klt, DetectorKind detector);

struct EssentialRansacParams {
  double confidence = 0.999;
  double threshold_px = 1.0;  // inlier distance to the epipolar line
  int max_iterations = 1000;
  std::uint32_t seed = 0;  // USAC's random generator state, set on every call

  sim::Problems validate() const;
};

struct VoParams {
  PinholeIntrinsics camera;
  DetectorConfig detector;
  KltParams klt;
  EssentialRansacParams ransac;
  // Re-detect when fewer points are tracked. 0 means the upper end of the detector's Dynamic
  // Thresholding count range at the image's resolution — the classic KITTI mono pipeline's
  // 2000 — so that, as there, the detector (and its threshold feedback) runs on almost every frame.
  std::size_t min_tracked = 0;
  std::size_t min_inliers = 8;  // fewer pose inliers than this: the pose is not updated
  double min_scale = 0.0;       // scale <= min_scale: the pose is not updated (robot at rest)
  GroundPlaneParams ground_plane;  // used when vo_step is given a GroundPlaneCue

  sim::Problems validate() const;
};

struct VoState {
  bool started = false;
  std::uint64_t frame_index = 0;  // frames consumed so far
  cv::Mat previous_image;
  std::vector<cv::Mat> previous_pyramid;
  std::vector<cv::Point2f> previous_points;
  Pose pose = Pose::Identity();
  DetectorState detector;
  // With a ground-plane cue: the scale of the last frame whose fit found the floor, smoothed
  // (GroundPlaneParams::smoothing); none before the first.
  std::optional<double> ground_scale;
};

VoState initial_vo_state(const VoParams& params);

struct VoStepResult {
  Pose pose = Pose::Identity();      // camera-to-world after this frame
  Pose relative = Pose::Identity();  // this frame in the previous frame's coordinates
  bool pose_updated = false;
  std::size_t tracked = 0;    // points tracked from the previous frame
  std::size_t inliers = 0;    // correspondences supporting the recovered pose
  bool redetected = false;
  std::size_t detected = 0;   // keypoints found when re-detecting
  double detector_threshold = 0.0;  // threshold of this frame's detection, if any
  double scale = 0.0;               // the distance the translation was scaled to
  std::optional<GroundPlaneFit> ground_plane;  // with a cue, on a frame whose pose was recovered
  VoStepWork work;
};

// Consumes one 8-bit single-channel frame. `scale` is the distance travelled since the previous
// frame (ignored on the first frame). With `ground` (what the robot knows of the floor at this
// frame), the scale is the floor's instead (autonomy/navigate/ground_plane.hpp): the fit of this
// frame's correspondences smoothed into VoState::ground_scale, which a frame without enough floor
// points keeps (the motion as fast as at the last fit); `scale` is then ignored. A frame whose fit
// says the camera only turned (GroundPlaneFit::moved false) turns the pose, by the cue's measured
// rotation when it has one, and does not move it.
VoStepResult vo_step(VoState& state, const cv::Mat& image, double scale, const VoParams& params,
                     const GroundPlaneCue* ground = nullptr);

// Runs vo_step over a sequence; returns one pose per frame and adds all work to `total`.
Trajectory run_visual_odometry(const std::vector<cv::Mat>& images, const std::vector<double>& scales,
                               const VoParams& params, VoStepWork* total = nullptr);

// OpenCV's RANSAC stopping rule: hypotheses needed to draw one all-inlier minimal sample of
// `sample_size` points with probability `confidence` when a fraction `outlier_ratio` are outliers.
std::uint64_t ransac_hypotheses(double confidence, double outlier_ratio, int sample_size, int max_iterations);

}  // namespace mite::navigate
