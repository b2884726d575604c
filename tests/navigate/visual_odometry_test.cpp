// Monocular VO on ray-cast frames with exact ground truth.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <cmath>
#include <cstring>
#include <numbers>

#include "autonomy/navigate/slipd_training.hpp"
#include "autonomy/navigate/trajectory_metrics.hpp"
#include "autonomy/navigate/visual_odometry.hpp"
#include "tests/navigate/synthetic_scene.hpp"

namespace mite::navigate {
namespace {

using testing::SyntheticRoom;

const cv::Size kSize(128, 128);

VoParams test_params() { return testing::test_vo_params(kSize); }

double angle_deg(const Eigen::Matrix3d& rotation) {
  return Eigen::AngleAxisd(rotation).angle() * 180.0 / std::numbers::pi;
}

double direction_error_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

std::vector<cv::Mat> render_all(const SyntheticRoom& room, const Trajectory& poses, double noise_sigma = 0.0) {
  sim::RandomStream noise(5, "test/vo/noise");
  std::vector<cv::Mat> frames;
  for (const Pose& pose : poses) {
    cv::Mat frame = room.render(pose, testing::test_camera(kSize), kSize);
    if (noise_sigma > 0.0) frame = testing::add_gaussian_noise(frame, noise_sigma, noise);
    frames.push_back(frame);
  }
  return frames;
}

// Stated tolerance: rotation within 0.5 degrees, translation direction within 3 degrees.
TEST(VisualOdometry, RecoversKnownMotionBetweenTwoFrames) {
  const SyntheticRoom room;
  const Pose first = Pose::Identity();
  const Pose second = testing::pose_from_yaw(3.0 * std::numbers::pi / 180.0, {0.12, 0.03, 0.35});
  const auto frames = render_all(room, {first, second});
  const VoParams params = test_params();
  VoState state = initial_vo_state(params);
  const VoStepResult start = vo_step(state, frames[0], 0.0, params);
  EXPECT_TRUE(start.redetected);
  EXPECT_GE(start.detected, 100u);
  const double scale = (second.translation() - first.translation()).norm();
  const VoStepResult step = vo_step(state, frames[1], scale, params);
  ASSERT_TRUE(step.pose_updated);
  const Pose truth = first.inverse() * second;
  std::printf("two frames: rotation error %.3f deg, translation direction error %.3f deg, %zu inliers\n",
              angle_deg(step.relative.linear().transpose() * truth.linear()),
              direction_error_deg(step.relative.translation(), truth.translation()), step.inliers);
  EXPECT_LT(angle_deg(step.relative.linear().transpose() * truth.linear()), 0.5);
  EXPECT_LT(direction_error_deg(step.relative.translation(), truth.translation()), 3.0);
  EXPECT_NEAR(step.relative.translation().norm(), scale, 1e-9);
  EXPECT_GE(step.inliers, 50u);
  // Work is reported for every stage.
  EXPECT_EQ(step.work.tracker.points, start.detected);
  EXPECT_GT(step.work.tracker.window_pixel_visits, 0u);
  EXPECT_EQ(step.work.ransac.points, step.tracked);
  EXPECT_GE(step.work.ransac.hypotheses, 1u);
  EXPECT_EQ(step.work.ransac.residual_evaluations, step.work.ransac.hypotheses * step.tracked);
  EXPECT_GT(start.work.detector.comparisons, 0u);
}

// Window 0 means the detector's own window: the run is the very run with that window given,
// and the tracker's work is counted with it.
TEST(VisualOdometry, WindowZeroTracksWithTheDetectorsWindow) {
  KltParams klt;
  EXPECT_EQ(klt.window, 0);
  EXPECT_EQ(klt_window_for(klt, DetectorKind::fast), 16);
  EXPECT_EQ(klt_window_for(klt, DetectorKind::fast_dt), 16);
  EXPECT_EQ(klt_window_for(klt, DetectorKind::slipd), 24);
  klt.window = 21;
  EXPECT_EQ(klt_window_for(klt, DetectorKind::slipd), 21);

  const SyntheticRoom room;
  const auto frames = render_all(room, {Pose::Identity(), testing::pose_from_yaw(0.02, {0.05, 0.0, 0.1})});
  auto second_step = [&](int window) {
    VoParams params = test_params();
    params.klt.window = window;
    VoState state = initial_vo_state(params);
    vo_step(state, frames[0], 0.0, params);
    return vo_step(state, frames[1], 0.05, params);
  };
  const VoStepResult by_detector = second_step(0);
  const VoStepResult given = second_step(16);
  const VoStepResult other = second_step(21);
  EXPECT_TRUE(by_detector.pose.matrix() == given.pose.matrix());
  EXPECT_EQ(by_detector.tracked, given.tracked);
  EXPECT_EQ(by_detector.work.tracker.window_pixel_visits, given.work.tracker.window_pixel_visits);
  EXPECT_EQ(given.work.tracker.window_pixel_visits * 21 * 21, other.work.tracker.window_pixel_visits * 16 * 16);
}

// LK reports "found" for patches it could not match; the error limit drops them. The second
// frame is the first with its right half replaced by strong noise: with the limit, no track
// survives there; without it, LK keeps many.
TEST(VisualOdometry, TrackErrorLimitDropsTracksThatDoNotMatch) {
  const SyntheticRoom room;
  const cv::Mat first = room.render(Pose::Identity(), testing::test_camera(kSize), kSize);
  sim::RandomStream noise(9, "test/vo/klt_error");
  cv::Mat second = first.clone();
  const cv::Mat noisy = testing::add_gaussian_noise(first, 60.0, noise);
  noisy(cv::Rect(64, 0, 64, 128)).copyTo(second(cv::Rect(64, 0, 64, 128)));

  auto tracked_in_noise = [&](double max_error, std::size_t& tracked) {
    VoParams params = test_params();
    params.min_tracked = 1;  // keep the tracked points, so they can be inspected
    params.klt.max_error = max_error;
    VoState state = initial_vo_state(params);
    vo_step(state, first, 0.0, params);
    tracked = vo_step(state, second, 0.1, params).tracked;
    std::size_t in_noise = 0;
    // Beyond half a window from the boundary, a patch sees only noise.
    for (const cv::Point2f& p : state.previous_points) in_noise += p.x > 64.0f + 8.0f;
    return in_noise;
  };
  std::size_t tracked_all = 0, tracked_limited = 0;
  const std::size_t kept_without_limit = tracked_in_noise(0.0, tracked_all);
  const std::size_t kept_with_limit = tracked_in_noise(12.0, tracked_limited);
  std::printf("tracks in the noisy half: %zu of %zu without a limit, %zu of %zu with 12\n", kept_without_limit,
              tracked_all, kept_with_limit, tracked_limited);
  EXPECT_GE(kept_without_limit, 20u);
  EXPECT_EQ(kept_with_limit, 0u);
  EXPECT_GE(tracked_limited, 40u);  // the clean half still tracks
}

TEST(VisualOdometry, ShortSequenceFollowsGroundTruth) {
  const SyntheticRoom room;
  const Trajectory truth = testing::forward_trajectory(40, 0.06, 0.01);
  const auto frames = render_all(room, truth);
  VoStepWork work;
  const Trajectory estimate = run_visual_odometry(frames, ground_truth_scales(truth), test_params(), &work);
  ASSERT_EQ(estimate.size(), truth.size());
  double path = 0.0;
  for (double s : ground_truth_scales(truth)) path += s;
  const PositionErrors errors = position_errors(estimate, truth);
  std::printf("40 frames, path %.3f m: mean error %.4f m, final error %.4f m, final rotation error %.3f deg\n", path,
              errors.mean_euclidean, (estimate.back().translation() - truth.back().translation()).norm(),
              angle_deg(estimate.back().linear().transpose() * truth.back().linear()));
  // Stated tolerance: mean position error below 3 % and final error below 6 % of the path.
  EXPECT_LT(errors.mean_euclidean, 0.03 * path) << "path " << path;
  EXPECT_LT((estimate.back().translation() - truth.back().translation()).norm(), 0.06 * path);
  EXPECT_LT(angle_deg(estimate.back().linear().transpose() * truth.back().linear()), 3.0);
  EXPECT_GT(work.detector.pixels_tested, 0u);
  EXPECT_GT(work.ransac.hypotheses, 0u);
}

// mite's LK and OpenCV's differ only in how their float window sums round, so VO follows the
// same path with either: on this noisy sequence the two trajectories stay within a millimetre
// of each other (the path is 1.1 m), and mite's is the one a default VoParams uses.
TEST(VisualOdometry, MitesAndOpenCvsTrackersFollowTheSamePath) {
  const SyntheticRoom room;
  const Trajectory truth = testing::forward_trajectory(20, 0.06, 0.015);
  const auto frames = render_all(room, truth, 10.0);
  const auto scales = ground_truth_scales(truth);
  EXPECT_EQ(VoParams{}.klt.tracker, KltTracker::mite);
  VoParams with_opencv = test_params();
  with_opencv.klt.tracker = KltTracker::opencv;
  VoStepWork mite_work, opencv_work;
  const Trajectory ours = run_visual_odometry(frames, scales, test_params(), &mite_work);
  const Trajectory theirs = run_visual_odometry(frames, scales, with_opencv, &opencv_work);
  ASSERT_EQ(ours.size(), theirs.size());
  double largest_gap = 0.0;
  bool any_bit_differs = false;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    largest_gap = std::max(largest_gap, (ours[i].translation() - theirs[i].translation()).norm());
    any_bit_differs |= std::memcmp(ours[i].matrix().data(), theirs[i].matrix().data(), sizeof(double) * 16) != 0;
  }
  std::printf("largest position gap between the trackers: %.6f m\n", largest_gap);
  EXPECT_LT(largest_gap, 1e-3);
  EXPECT_TRUE(any_bit_differs) << "the two trackers round differently: identical bits mean one tracker ran twice";
  EXPECT_EQ(mite_work.tracker.points, opencv_work.tracker.points);
}

TEST(VisualOdometry, RepeatsBitForBit) {
  const SyntheticRoom room;
  const Trajectory truth = testing::forward_trajectory(20, 0.06, 0.015);
  const auto frames = render_all(room, truth, 10.0);
  const auto scales = ground_truth_scales(truth);
  const Trajectory a = run_visual_odometry(frames, scales, test_params());
  cv::theRNG().state = 0x1234567890ull;  // a different global OpenCV RNG state must not matter
  const Trajectory b = run_visual_odometry(frames, scales, test_params());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::memcmp(a[i].matrix().data(), b[i].matrix().data(), sizeof(double) * 16), 0) << "pose " << i;
  }
}

// Neither the USAC call VO makes (explicit seed) nor classic RANSAC (DESIGN.md's platform
// fact) depends on OpenCV's global generator.
TEST(VisualOdometry, EssentialMatrixEstimationIgnoresTheGlobalRng) {
  const SyntheticRoom room;
  const auto frames = render_all(room, {Pose::Identity(), testing::pose_from_yaw(0.03, {0.1, 0.0, 0.3})}, 8.0);
  std::vector<cv::Point2f> p0, p1;
  cv::goodFeaturesToTrack(frames[0], p0, 200, 0.01, 3);
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(frames[0], frames[1], p0, p1, status, err);
  const cv::Mat k(testing::test_camera(kSize).matrix());
  cv::UsacParams usac;
  usac.randomGeneratorState = 5;
  auto estimate = [&](bool use_usac, cv::Mat& mask) {
    return use_usac ? cv::findEssentialMat(p1, p0, k, k, cv::noArray(), cv::noArray(), mask, usac)
                    : cv::findEssentialMat(p1, p0, k, cv::RANSAC, 0.999, 1.0, 1000, mask);
  };
  for (bool use_usac : {true, false}) {
    cv::Mat first_mask, second_mask;
    cv::theRNG().state = 1;
    const cv::Mat e1 = estimate(use_usac, first_mask);
    cv::theRNG().state = 987654321;
    for (int i = 0; i < 17; ++i) cv::theRNG().next();
    const cv::Mat e2 = estimate(use_usac, second_mask);
    ASSERT_EQ(e1.size(), e2.size());
    ASSERT_FALSE(e1.empty());
    EXPECT_EQ(std::memcmp(e1.data, e2.data, e1.total() * e1.elemSize()), 0) << (use_usac ? "USAC" : "RANSAC");
    EXPECT_EQ(cv::countNonZero(first_mask != second_mask), 0);
  }
}

TEST(VisualOdometry, RansacHypothesesFollowOpenCvsStoppingRule) {
  // log(1 - 0.999) / log(1 - 0.5^5) = 217.6 -> 218.
  EXPECT_EQ(ransac_hypotheses(0.999, 0.5, 5, 1000), 218u);
  EXPECT_EQ(ransac_hypotheses(0.999, 0.0, 5, 1000), 1u);
  EXPECT_EQ(ransac_hypotheses(0.999, 0.95, 5, 1000), 1000u);
}

TEST(VisualOdometry, RefusesBadInput) {
  VoParams params = test_params();
  params.camera.fx = 0.0;
  params.klt.window = 1;
  params.klt.max_error = -1.0;
  const auto problems = params.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].rfind("camera/fx", 0), 0u);
  EXPECT_EQ(problems[1].rfind("klt/window", 0), 0u);
  EXPECT_EQ(problems[2].rfind("klt/max_error", 0), 0u);
  VoState state = initial_vo_state(test_params());
  EXPECT_THROW(vo_step(state, cv::Mat(), 0.0, test_params()), std::invalid_argument);
  vo_step(state, cv::Mat(kSize, CV_8UC1, cv::Scalar(0)), 0.0, test_params());
  EXPECT_THROW(vo_step(state, cv::Mat(64, 64, CV_8UC1, cv::Scalar(0)), 0.1, test_params()), std::invalid_argument);
  EXPECT_THROW(vo_step(state, cv::Mat(kSize, CV_8UC1, cv::Scalar(0)), -1.0, test_params()), std::invalid_argument);
}


TEST(VisualOdometry, RunsWithEveryDetectorKind) {
  const SyntheticRoom room;
  const Trajectory truth = testing::forward_trajectory(25, 0.06, 0.01);
  const auto frames = render_all(room, truth);
  double path = 0.0;
  for (double s : ground_truth_scales(truth)) path += s;
  for (DetectorKind kind : {DetectorKind::fast, DetectorKind::fast_dt, DetectorKind::slipd}) {
    VoParams params = test_params();
    params.detector.kind = kind;
    params.detector.fast.threshold = 20;
    params.detector.slipd_mask = random_sparse_mask(7, 8, 0.01, 2);
    params.detector.slipd_threshold.count_lo = 120;
    params.detector.slipd_threshold.count_hi = 300;
    VoStepWork work;
    const Trajectory estimate = run_visual_odometry(frames, ground_truth_scales(truth), params, &work);
    const PositionErrors errors = position_errors(estimate, truth);
    std::printf("%s: mean error %.4f m over a %.3f m path\n", to_string(kind).data(), errors.mean_euclidean, path);
    EXPECT_LT(errors.mean_euclidean, 0.05 * path) << to_string(kind);
    if (kind == DetectorKind::slipd) {
      EXPECT_GT(work.detector.macs, 0u);
    } else {
      EXPECT_EQ(work.detector.macs, 0u);
    }
  }
}

}  // namespace
}  // namespace mite::navigate
