#pragma once
// Monocular VO's metric scale from the floor (the ground-plane cue of KITTI's monocular
// methods): the camera's height above a flat floor is known (a ground robot's mount, a flying
// robot's altimeter), and the frame pair's correspondences, triangulated with the recovered
// relative pose at a unit baseline, put the floor at some distance d below the camera; the
// baseline in metres is then height / d.
//
// Which points are the floor: with the floor's normal known (the gravity direction in the
// camera, from the robot's attitude), each point below the horizon has a height below the
// camera, in baselines. Nothing is below the floor, and everything else below the camera
// (walls, obstacles, cards standing on the floor) lies between the camera and the floor, with
// heights spread over (0, d); the floor's points all have height d. So the floor is the
// densest cluster of heights (the most points within a relative band; a tie goes to the lower
// surface), and d is the median of that cluster. Deterministic: no sampling, every point seeds
// one candidate band (a one-point RANSAC tried exhaustively on the sorted heights).
//
// A point counts only with parallax (it moved in the image by more than the camera's rotation,
// as the robot's gyroscope measured it, explains):
// without, its depth is noise. When most points below the horizon have none, the camera turned
// on the spot or stood still: its essential matrix's translation is noise too, and the frame's
// translation is 0 (without that rule a rig turning on the spot kept the scale of its last
// straight frame and slid away: explore seed 3, 0 of 2 targets).
//
// Counting rule (fp32, by hand; GroundPlaneWork in autonomy/navigate/op_counts.hpp):
//   - per correspondence tried: its ray (kRayElementwiseOps: 2 subtractions, 2 divisions), the
//     depression test (kDepressionMacs: the ray's dot product with the down direction and its
//     squared length; kDepressionComparisons: the sign test and the comparison of the squares,
//     no square root);
//   - per point below the horizon: its parallax (kParallaxMacs: the ray rotated, 9, its
//     projection, 2, the squared distance to the previous frame's point, 2;
//     kParallaxElementwiseOps: 2 divisions, 2 subtractions; kParallaxComparisons: the depth's
//     sign and the threshold);
//   - per point with parallax: the depth solve (12 MACs, as the cheirality test counts it,
//     kTriangulationMacs) and its height (kHeightMacs: the 3-term dot product times the depth),
//     with kDepthComparisons for the positive-depth tests;
//   - per fit: sorting the n heights, n ceil(log2 n) comparisons (an upper bound of the merge
//     sort's), and the band search, 2 n comparisons (each end of the window passes every height
//     once), plus the band's bound per candidate (1 MAC each), and the scale's division.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "autonomy/navigate/op_counts.hpp"
#include "autonomy/navigate/pinhole_camera.hpp"
#include "autonomy/navigate/relative_pose.hpp"
#include "sim/problems.hpp"

namespace mite::navigate {

inline constexpr std::uint64_t kRayElementwiseOps = 4;
inline constexpr std::uint64_t kDepressionMacs = 6;
inline constexpr std::uint64_t kDepressionComparisons = 2;
inline constexpr std::uint64_t kParallaxMacs = 13;
inline constexpr std::uint64_t kParallaxElementwiseOps = 4;
inline constexpr std::uint64_t kParallaxComparisons = 2;
inline constexpr std::uint64_t kTriangulationMacs = 12;
inline constexpr std::uint64_t kHeightMacs = 4;
inline constexpr std::uint64_t kDepthComparisons = 2;

struct GroundPlaneParams {
  // Only points seen at least this far below the horizon: nearer the horizon the floor is far
  // and its parallax small. Degrees, (0, 90).
  double min_depression_deg = 10.0;
  // The floor cluster's relative width: heights within [h, h (1 + band)]. (0, 1].
  double band = 0.15;
  // Fewer points in the floor cluster than this: no scale from this frame. >= 1.
  std::size_t min_points = 5;
  // The scale used is an exponential moving average of the frames' fits: new = smoothing x
  // previous + (1 - smoothing) x this frame's. [0, 1). A single frame's fit is off by about 11 %
  // (explore seed 9: the fits' ratio to the true step 1.01 +- 0.11); 0.5 succeeded on 7 of 10
  // explore seeds against 5 of 10 with 0 (docs/RESULTS.md).
  double smoothing = 0.5;
  // A point whose parallax (its displacement beyond what the rotation explains) is under this
  // gives no depth; when most points below the horizon have none, the camera did not move.
  // Pixels, >= 0.
  double min_parallax_px = 1.0;

  sim::Problems validate() const;
};

// What the robot knows of the floor at the current frame: the down direction (gravity) in the
// current camera's optical frame (x right, y down, z forward), unit length, and the camera's
// height above the floor, metres.
struct GroundPlaneCue {
  cv::Vec3d down{0.0, 1.0, 0.0};
  double camera_height_m = 0.0;
  // The camera's rotation since the previous frame as the robot measured it (its gyroscope:
  // X_previous = R X_current), for the parallax test; none: the essential matrix's. Under a turn
  // on the spot the essential matrix is degenerate and its rotation can be far off (explore seed
  // 5: a rig turning in place showed parallax against it on most points).
  std::optional<cv::Matx33d> previous_from_current;
};

struct GroundPlaneFit {
  // False when most points below the horizon show no parallax: the camera turned on the spot or
  // stood still, and the frame's translation is 0.
  bool moved = false;
  std::optional<double> scale;       // metres per unit baseline; none when too few floor points
  double floor_distance = 0.0;       // the floor's distance below the camera, in baselines
  std::size_t floor_points = 0;      // points in the floor cluster
  std::size_t heights = 0;           // points below the horizon with positive depths
  GroundPlaneWork work;
};

// `pose` relates points1 (the current camera, camera 1) to points2 (the previous): X2 = R X1 + t
// with |t| = 1. Only correspondences with a non-zero entry in `mask` (empty: all) are used.
GroundPlaneFit fit_ground_plane(const RelativePose& pose, const std::vector<cv::Point2f>& points1,
                                const std::vector<cv::Point2f>& points2, const PinholeIntrinsics& camera,
                                const cv::Mat& mask, const GroundPlaneCue& cue, const GroundPlaneParams& params);

// The densest band of `heights` (sorted ascending, all > 0): the most values in [h, h (1 + band)]
// for some h among them, the band of larger heights (the lower surface) on a tie; returns
// {first index, count}.
std::pair<std::size_t, std::size_t> densest_band(const std::vector<double>& heights, double band);

}  // namespace mite::navigate
