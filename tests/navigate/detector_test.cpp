// FAST work counting, Dynamic Thresholding rules, and the detector front end.
#include <gtest/gtest.h>

#include <opencv2/features2d.hpp>

#include "autonomy/navigate/dynamic_threshold.hpp"
#include "autonomy/navigate/fast_detector.hpp"
#include "autonomy/navigate/keypoint_detector.hpp"
#include "tests/navigate/synthetic_scene.hpp"

namespace mite::navigate {
namespace {

using testing::SyntheticRoom;

TEST(FastWork, UniformImageStopsEveryPixelAtTheFirstStage) {
  const cv::Mat flat(20, 30, CV_8UC1, cv::Scalar(90));
  const DetectorWork work = count_fast_work(flat, 50, true);
  EXPECT_EQ(work.pixels_tested, 14u * 24u);
  EXPECT_EQ(work.comparisons, 2u * 14u * 24u);
  EXPECT_EQ(work.candidates, 0u);
  EXPECT_EQ(work.nms_comparisons, 0u);
  EXPECT_EQ(work.macs, 0u);
}

TEST(FastWork, IsolatedBrightPixelHandCounted) {
  // 7 x 7: one testable centre, brighter than all 16 circle pixels by more than the threshold.
  cv::Mat image(7, 7, CV_8UC1, cv::Scalar(100));
  image.at<unsigned char>(3, 3) = 200;
  const DetectorWork work = count_fast_work(image, 50, true);
  EXPECT_EQ(work.pixels_tested, 1u);
  // 2 + 6 + 8 staged comparisons, then 9 arc positions until 9 contiguous darker pixels.
  EXPECT_EQ(work.comparisons, 2u + 6u + 8u + 9u);
  EXPECT_EQ(work.candidates, 1u);
  EXPECT_EQ(work.nms_comparisons, 8u);
  // At threshold 100 the difference (exactly 100) is not strictly above it.
  const DetectorWork at_limit = count_fast_work(image, 100, false);
  EXPECT_EQ(at_limit.comparisons, 2u);
  EXPECT_EQ(at_limit.candidates, 0u);
}

TEST(FastWork, CandidatesMatchOpenCvWithoutSuppression) {
  const SyntheticRoom room;
  const cv::Size size(128, 128);
  sim::RandomStream noise(3, "test/noise");
  const cv::Mat clean = room.render(testing::pose_from_yaw(0.2, {0.3, 0.0, 1.0}), testing::test_camera(size), size);
  for (const cv::Mat& image : {clean, testing::add_gaussian_noise(clean, 15.0, noise)}) {
    for (int threshold : {5, 20, 50}) {
      std::vector<cv::KeyPoint> corners;
      cv::FAST(image, corners, threshold, false);
      const DetectorWork work = count_fast_work(image, threshold, false);
      EXPECT_EQ(work.candidates, corners.size()) << "threshold " << threshold;
      EXPECT_GE(work.comparisons, 2 * work.pixels_tested);
    }
  }
}

// The counting rule written out step by step: the staged tests, then a walk over the circle
// and its first 8 pixels again that stops where 9 contiguous pixels of the polarity end.
DetectorWork walked_fast_work(const cv::Mat& image, int threshold) {
  static const int circle[16][2] = {{0, 3}, {1, 3}, {2, 2}, {3, 1}, {3, 0}, {3, -1}, {2, -2}, {1, -3},
                                    {0, -3}, {-1, -3}, {-2, -2}, {-3, -1}, {-3, 0}, {-3, 1}, {-2, 2}, {-1, 3}};
  DetectorWork work;
  for (int y = 3; y < image.rows - 3; ++y) {
    for (int x = 3; x < image.cols - 3; ++x) {
      const int v = image.at<unsigned char>(y, x);
      auto polarity_of = [&](int k) {
        const int d = image.at<unsigned char>(y + circle[k % 16][1], x + circle[k % 16][0]) - v;
        return d < -threshold ? 1 : (d > threshold ? 2 : 0);
      };
      ++work.pixels_tested;
      work.comparisons += 2;
      int d = polarity_of(0) | polarity_of(8);
      if (d == 0) continue;
      d &= (polarity_of(2) | polarity_of(10)) & (polarity_of(4) | polarity_of(12)) & (polarity_of(6) | polarity_of(14));
      work.comparisons += 6;
      if (d == 0) continue;
      d &= (polarity_of(1) | polarity_of(9)) & (polarity_of(3) | polarity_of(11)) & (polarity_of(5) | polarity_of(13)) &
           (polarity_of(7) | polarity_of(15));
      work.comparisons += 8;
      bool corner = false;
      for (int polarity = 1; polarity <= 2 && !corner; ++polarity) {
        if ((d & polarity) == 0) continue;
        int run = 0;
        for (int k = 0; k < 24 && !corner; ++k) {
          ++work.comparisons;
          run = (polarity_of(k) & polarity) ? run + 1 : 0;
          corner = run >= 9;
        }
      }
      if (corner) ++work.candidates;
    }
  }
  return work;
}

TEST(FastWork, CountsEveryStepOfTheWalkedRule) {
  const SyntheticRoom room;
  const cv::Size size(96, 80);
  sim::RandomStream noise(11, "test/noise");
  const cv::Mat clean = room.render(testing::pose_from_yaw(-0.4, {0.1, 0.2, 1.0}), testing::test_camera(size), size);
  cv::Mat random_pixels(40, 50, CV_8UC1);
  for (int i = 0; i < random_pixels.rows * random_pixels.cols; ++i)
    random_pixels.data[i] = static_cast<unsigned char>(noise.uniform_int(0, 255));
  for (const cv::Mat& image : {clean, testing::add_gaussian_noise(clean, 25.0, noise), random_pixels}) {
    for (int threshold : {0, 3, 10, 30, 60}) {
      const DetectorWork expected = walked_fast_work(image, threshold);
      const DetectorWork work = count_fast_work(image, threshold, false);
      EXPECT_EQ(work.pixels_tested, expected.pixels_tested);
      EXPECT_EQ(work.comparisons, expected.comparisons) << "threshold " << threshold;
      EXPECT_EQ(work.candidates, expected.candidates) << "threshold " << threshold;
      EXPECT_GT(expected.candidates, 0u) << "threshold " << threshold;
    }
  }
}

TEST(FastDetector, MatchesOpenCvAndValidates) {
  const SyntheticRoom room;
  const cv::Size size(128, 128);
  const cv::Mat image = room.render(Pose::Identity(), testing::test_camera(size), size);
  std::vector<cv::KeyPoint> expected;
  cv::FAST(image, expected, 30, true);
  FastParams params;
  params.threshold = 30;
  const KeypointDetection detection = detect_fast(image, params);
  ASSERT_EQ(detection.keypoints.size(), expected.size());
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(detection.keypoints.front().pt, expected.front().pt);
  EXPECT_EQ(detection.work.nms_comparisons, 8 * detection.work.candidates);
  EXPECT_GE(detection.work.candidates, detection.keypoints.size());

  params.threshold = 300;
  const auto problems = params.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("threshold"), std::string::npos);
  EXPECT_THROW(detect_fast(cv::Mat(10, 10, CV_32F), FastParams{}), std::invalid_argument);
}

TEST(DynamicThreshold, PaperRulesAndClamping) {
  const DynamicThresholdParams params;
  const CountRange range{1000, 2000};
  EXPECT_DOUBLE_EQ(next_threshold(50.0, 2001, range, params), 50.0 * 1.1);
  EXPECT_DOUBLE_EQ(next_threshold(50.0, 999, range, params), 50.0 * 0.9);
  EXPECT_DOUBLE_EQ(next_threshold(50.0, 1000, range, params), 50.0);
  EXPECT_DOUBLE_EQ(next_threshold(50.0, 2000, range, params), 50.0);
  EXPECT_DOUBLE_EQ(next_threshold(250.0, 5000, range, params), 255.0);
  EXPECT_DOUBLE_EQ(next_threshold(1.05, 0, range, params), 1.0);
}

TEST(DynamicThreshold, RangeScalesWithPixelCountUnlessGiven) {
  DynamicThresholdParams params;
  const CountRange kitti = count_range_for(params, 1241, 376);
  EXPECT_EQ(kitti.lo, 1000u);
  EXPECT_EQ(kitti.hi, 2000u);
  // 128 * 128 / (1241 * 376) = 0.035112...: 35.11 -> 35, 70.22 -> 70.
  const CountRange small = count_range_for(params, 128, 128);
  EXPECT_EQ(small.lo, 35u);
  EXPECT_EQ(small.hi, 70u);
  params.count_lo = 10;
  params.count_hi = 20;
  const CountRange given = count_range_for(params, 128, 128);
  EXPECT_EQ(given.lo, 10u);
  EXPECT_EQ(given.hi, 20u);
}

TEST(DynamicThreshold, ValidateNamesFields) {
  DynamicThresholdParams params;
  EXPECT_TRUE(params.validate().empty());
  params.up_rate = 0.9;
  params.down_rate = 1.2;
  params.count_lo = 30;
  params.count_hi = 10;
  const auto problems = params.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("count_lo"), std::string::npos);
  EXPECT_NE(problems[1].find("up_rate"), std::string::npos);
  EXPECT_NE(problems[2].find("down_rate"), std::string::npos);
}

TEST(DynamicThreshold, BringsTheCountIntoRangeOnANoisySequenceAndHoldsIt) {
  const SyntheticRoom room;
  const cv::Size size(128, 128);
  const auto camera = testing::test_camera(size);
  const Trajectory poses = testing::forward_trajectory(80, 0.05, 0.01);
  sim::RandomStream noise(11, "test/dt/noise");

  DetectorConfig dt;
  dt.kind = DetectorKind::fast_dt;
  DetectorState dt_state = initial_detector_state(dt);
  DetectorConfig fixed;
  fixed.kind = DetectorKind::fast;
  DetectorState fixed_state = initial_detector_state(fixed);
  const CountRange range = count_range_for(dt.dynamic_threshold, size.width, size.height);

  int settled_in_range = 0, settled_frames = 0, fixed_in_range = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat frame = testing::add_gaussian_noise(room.render(poses[i], camera, size), 25.0, noise);
    const DetectorStep dt_step = detect_keypoints(frame, dt, dt_state);
    const DetectorStep fixed_step = detect_keypoints(frame, fixed, fixed_state);
    const std::size_t count = dt_step.detection.keypoints.size();
    if (i >= 30) {
      ++settled_frames;
      settled_in_range += (count >= range.lo && count <= range.hi);
      const std::size_t f = fixed_step.detection.keypoints.size();
      fixed_in_range += (f >= range.lo && f <= range.hi);
    }
  }
  EXPECT_GE(settled_in_range, settled_frames * 9 / 10) << "DT count left the range too often";
  EXPECT_LT(fixed_in_range, settled_frames / 2) << "the fixed threshold should not already be in range";
}

TEST(KeypointDetector, KindNamesRoundTrip) {
  for (DetectorKind kind : {DetectorKind::fast, DetectorKind::fast_dt, DetectorKind::slipd}) {
    EXPECT_EQ(parse_detector_kind(to_string(kind)), kind);
  }
  EXPECT_FALSE(parse_detector_kind("orb").has_value());
  DetectorConfig config;
  config.kind = DetectorKind::slipd;  // no mask weights yet
  const auto problems = config.validate();
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].rfind("slipd_mask/weights", 0), 0u) << problems[0];
}

}  // namespace
}  // namespace mite::navigate
