// The ground-plane scale (autonomy/navigate/ground_plane.hpp) on ray-cast frames whose floor is
// at a known height: the synthetic room's floor is the plane y = y_max below camera 0, here
// 0.4 m (a low camera, as on a microrobot: the floor close enough to show parallax).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "autonomy/navigate/ground_plane.hpp"
#include "autonomy/navigate/visual_odometry.hpp"
#include "tests/navigate/synthetic_scene.hpp"

namespace mite::navigate {
namespace {

using testing::SyntheticRoom;

const cv::Size kSize(128, 128);
constexpr double kFloorY = 0.4;  // RoomParams::y_max: the floor, in camera 0's frame (y down)

testing::RoomParams room_with_floor(double wall_ahead_z = 14.0) {
  testing::RoomParams p;
  p.y_max = kFloorY;
  p.z_max = wall_ahead_z;
  return p;
}

VoParams test_params() { return testing::test_vo_params(kSize); }

// The camera's height above the floor at `pose` (level cameras: the room's y is down).
double height_at(const Pose& pose) { return kFloorY - pose.translation().y(); }

// What a robot on `truth` knows of the floor at frame i: level, its camera `height_factor` times
// as high as it is, and (from frame 1) the rotation since frame i - 1 as its gyroscope measures
// it, exactly.
GroundPlaneCue cue_at(const Trajectory& truth, std::size_t i, double height_factor = 1.0) {
  GroundPlaneCue cue{cv::Vec3d(0.0, 1.0, 0.0), height_factor * height_at(truth[i]), std::nullopt};
  if (i > 0) {
    const Eigen::Matrix3d turn = truth[i - 1].linear().transpose() * truth[i].linear();
    cv::Matx33d r;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r(a, b) = turn(a, b);
    cue.previous_from_current = r;
  }
  return cue;
}

TEST(GroundPlane, TheDensestBandIsTheFloorUnderAWallsSpreadOfHeights) {
  // A wall's points below the camera spread over (0, d); the floor's 5 points sit near d = 4.
  std::vector<double> heights = {0.3, 0.8, 1.1, 1.6, 2.0, 2.5, 3.1, 3.5, 3.95, 4.0, 4.02, 4.05, 4.1};
  const auto [first, count] = densest_band(heights, 0.05);
  EXPECT_EQ(count, 5u);
  EXPECT_DOUBLE_EQ(heights[first], 3.95);
  // A tie goes to the larger heights (the lower surface): {1, 1.02} and {2, 2.04}.
  const auto [tie_first, tie_count] = densest_band({1.0, 1.02, 2.0, 2.04}, 0.05);
  EXPECT_EQ(tie_count, 2u);
  EXPECT_EQ(tie_first, 2u);
}

// Exact correspondences of a known motion: the fitted scale is the step's length (to the
// float rounding of the pixels), whatever share of them lies on the walls.
TEST(GroundPlane, ExactCorrespondencesOfAKnownMotionGiveItsLength) {
  const SyntheticRoom room(room_with_floor(1.5));  // a wall 1.5 m ahead: its foot is below the horizon
  const auto camera = testing::test_camera(kSize);
  const Pose previous = Pose::Identity();
  const Pose current = testing::pose_from_yaw(0.03, {0.02, 0.0, 0.15});
  std::vector<cv::Point2f> p1, p2;  // current, previous
  for (int v = 4; v < 124; v += 6) {
    for (int u = 4; u < 124; u += 6) {
      const auto q = SyntheticRoom::project(previous, camera, room.cast(current, camera, u, v));
      if (!q) continue;
      p1.emplace_back(static_cast<float>(u), static_cast<float>(v));
      p2.emplace_back(static_cast<float>(q->x), static_cast<float>(q->y));
    }
  }
  const Pose relative = previous.inverse() * current;  // X_previous = R X_current + t
  RelativePose pose;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.rotation(r, c) = relative.linear()(r, c);
    pose.translation(r) = relative.translation().normalized()(r);
  }
  const GroundPlaneCue cue = cue_at({previous, current}, 1);
  const GroundPlaneFit fit = fit_ground_plane(pose, p1, p2, camera, cv::Mat(), cue, GroundPlaneParams{});
  ASSERT_TRUE(fit.scale.has_value());
  EXPECT_NEAR(*fit.scale, relative.translation().norm(), 0.005 * relative.translation().norm());
  EXPECT_GT(fit.floor_points, 20u);
  EXPECT_LT(fit.floor_points, fit.heights);  // the walls' points were there and left out

  // Counted as ground_plane.hpp's rule says: every ray tried, the ones below the horizon solved.
  EXPECT_EQ(fit.work.rays, p1.size());
  EXPECT_EQ(fit.work.fits, 1u);
  EXPECT_GE(fit.work.below_horizon, fit.work.heights);
  const sim::OpCounts ops = fit.work.ops();
  EXPECT_TRUE(fit.moved);
  EXPECT_EQ(ops.macs_fp32, static_cast<std::int64_t>(fit.work.rays * kDepressionMacs + fit.work.below_horizon * kParallaxMacs +
                                                      fit.work.with_parallax * (kTriangulationMacs + kHeightMacs) +
                                                      fit.work.heights));
  EXPECT_EQ(fit.work.search_comparisons, fit.work.heights * static_cast<std::uint64_t>(std::ceil(std::log2(fit.work.heights))) +
                                             2 * fit.work.heights);

  // The floor is only below the horizon: looking up (down = -y) there is no floor to find.
  const GroundPlaneFit upside = fit_ground_plane(pose, p1, p2, camera, cv::Mat(), {cv::Vec3d(0.0, -1.0, 0.0), 1.2, std::nullopt}, {});
  EXPECT_LT(upside.floor_points, fit.floor_points);
}

struct SequenceRun {
  std::vector<double> used, truth;  // each frame's scale and true step length, from frame 1
  double path_m = 0, true_path_m = 0;
  std::size_t fits_with_floor = 0;
};

// VO over rendered noisy frames of a forward walk with yaw and sway, its scale from the floor at
// `believed_height_factor` times the true camera height.
SequenceRun run_sequence(double believed_height_factor) {
  const SyntheticRoom room(room_with_floor());
  const Trajectory truth = testing::forward_trajectory(30, 0.06, 0.01);
  const VoParams params = test_params();
  VoState state = initial_vo_state(params);
  sim::RandomStream noise(11, "test/ground_plane/noise");
  SequenceRun run;
  Pose previous_estimate = Pose::Identity();
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const cv::Mat frame = testing::add_gaussian_noise(room.render(truth[i], params.camera, kSize), 2.0, noise);
    const GroundPlaneCue cue = cue_at(truth, i, believed_height_factor);
    const VoStepResult step = vo_step(state, frame, 0.0, params, &cue);
    if (i == 0) continue;
    run.used.push_back(step.scale);
    run.truth.push_back((truth[i].translation() - truth[i - 1].translation()).norm());
    run.fits_with_floor += step.ground_plane && step.ground_plane->scale;
    run.path_m += (step.pose.translation() - previous_estimate.translation()).norm();
    run.true_path_m += run.truth.back();
    previous_estimate = step.pose;
  }
  return run;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Stated bound: each step's scale within 10 % of its true length in the median, the path's length
// within 5 %, and the floor found on at least 90 % of the frames.
TEST(GroundPlane, VoOnARenderedWalkRecoversItsStepsFromTheFloor) {
  const SequenceRun run = run_sequence(1.0);
  std::vector<double> relative_errors;
  for (std::size_t k = 0; k < run.used.size(); ++k) relative_errors.push_back(std::abs(run.used[k] / run.truth[k] - 1.0));
  EXPECT_LT(median(relative_errors), 0.10);
  EXPECT_NEAR(run.path_m, run.true_path_m, 0.05 * run.true_path_m);
  EXPECT_GE(run.fits_with_floor, run.used.size() * 9 / 10);
}

// The height is really used: a robot that believes its camera 1.5 times higher than it is
// measures every step 1.5 times longer.
TEST(GroundPlane, AWrongCameraHeightScalesThePathByTheSameFactor) {
  const SequenceRun right = run_sequence(1.0), wrong = run_sequence(1.5);
  EXPECT_NEAR(wrong.path_m / right.path_m, 1.5, 0.01);
  EXPECT_NEAR(wrong.path_m / wrong.true_path_m, 1.5, 0.1);
}

// Turning on the spot: no parallax, so no translation, whatever the essential matrix's noise
// says; the scale kept from the walk before is not used (it slid a rig away on explore seed 3).
TEST(GroundPlane, TurningOnTheSpotAfterAWalkAddsNoTranslation) {
  const SyntheticRoom room(room_with_floor());
  const VoParams params = test_params();
  VoState state = initial_vo_state(params);
  sim::RandomStream noise(12, "test/ground_plane/noise");
  Trajectory truth = testing::forward_trajectory(8, 0.06, 0.0);
  const Eigen::Vector3d spot = truth.back().translation();
  for (int k = 1; k <= 8; ++k) truth.push_back(testing::pose_from_yaw(0.04 * k, spot));
  Eigen::Vector3d at_turn_start = Eigen::Vector3d::Zero();
  std::size_t still = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const cv::Mat frame = testing::add_gaussian_noise(room.render(truth[i], params.camera, kSize), 2.0, noise);
    const GroundPlaneCue cue = cue_at(truth, i);
    const VoStepResult step = vo_step(state, frame, 0.0, params, &cue);
    if (i == 7) at_turn_start = step.pose.translation();
    if (i > 7) still += step.ground_plane && !step.ground_plane->moved;
  }
  ASSERT_TRUE(state.ground_scale.has_value());  // the walk was scaled
  EXPECT_GE(still, 7u);
  EXPECT_LT((state.pose.translation() - at_turn_start).norm(), 0.01);
}

TEST(GroundPlane, ParamsOutsideTheirRangesAreNamed) {
  GroundPlaneParams p;
  p.min_depression_deg = 90.0;
  p.band = 0.0;
  p.min_points = 0;
  p.smoothing = 1.0;
  p.min_parallax_px = -1.0;
  const sim::Problems problems = p.validate();
  ASSERT_EQ(problems.size(), 5u);
  EXPECT_EQ(problems[0].rfind("min_depression_deg", 0), 0u);
  EXPECT_EQ(problems[1].rfind("band", 0), 0u);
  EXPECT_EQ(problems[2].rfind("min_points", 0), 0u);
  EXPECT_EQ(problems[3].rfind("smoothing", 0), 0u);
  EXPECT_EQ(problems[4].rfind("min_parallax_px", 0), 0u);
}

}  // namespace
}  // namespace mite::navigate
