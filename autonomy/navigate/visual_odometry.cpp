#include "autonomy/navigate/visual_odometry.hpp"

#include "autonomy/navigate/pyramidal_lk.hpp"
#include "autonomy/navigate/relative_pose.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>

namespace mite::navigate {

sim::Problems KltParams::validate() const {
  sim::Problems problems;
  if (window != 0 && (window < 3 || window > 101)) {
    problems.push_back("window: expected 0 (by detector) or an integer in [3, 101], got " + std::to_string(window));
  }
  sim::require_int_in(problems, "pyramid_levels", pyramid_levels, 0, 8);
  sim::require_at_least(problems, "max_iterations", max_iterations, 1);
  sim::require_positive(problems, "epsilon", epsilon);
  sim::require_non_negative(problems, "max_error", max_error);
  return problems;
}

int klt_window_for(const KltParams& klt, DetectorKind detector) {
  if (klt.window != 0) return klt.window;
  return detector == DetectorKind::slipd ? 24 : 16;
}

sim::Problems EssentialRansacParams::validate() const {
  sim::Problems problems;
  if (!(confidence > 0.0 && confidence < 1.0)) problems.push_back("confidence: expected a number in (0, 1)");
  sim::require_positive(problems, "threshold_px", threshold_px);
  sim::require_at_least(problems, "max_iterations", max_iterations, 1);
  if (seed > 0x7fffffffu) problems.push_back("seed: expected an integer in [0, 2^31 - 1], got " + std::to_string(seed));
  return problems;
}

sim::Problems VoParams::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "camera", camera.validate());
  sim::append_nested(problems, "detector", detector.validate());
  sim::append_nested(problems, "klt", klt.validate());
  sim::append_nested(problems, "ransac", ransac.validate());
  if (min_inliers < 5) problems.push_back("min_inliers: expected an integer >= 5 (the essential matrix needs 5 points)");
  sim::append_nested(problems, "ground_plane", ground_plane.validate());
  sim::require_non_negative(problems, "min_scale", min_scale);
  return problems;
}

VoState initial_vo_state(const VoParams& params) {
  VoState state;
  state.detector = initial_detector_state(params.detector);
  return state;
}

std::uint64_t ransac_hypotheses(double confidence, double outlier_ratio, int sample_size, int max_iterations) {
  // Mirrors cv::RANSACUpdateNumIters; the loop always runs at least one hypothesis.
  const double p = std::clamp(confidence, 0.0, 1.0);
  const double ep = std::clamp(outlier_ratio, 0.0, 1.0);
  double num = std::max(1.0 - p, DBL_MIN);
  double denom = 1.0 - std::pow(1.0 - ep, sample_size);
  if (denom < DBL_MIN) return 1;
  num = std::log(num);
  denom = std::log(denom);
  const double needed = (denom >= 0.0 || -num >= max_iterations * (-denom)) ? max_iterations : std::round(num / denom);
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(needed));
}

namespace {

std::size_t redetect_threshold(const VoParams& params, const cv::Mat& image) {
  if (params.min_tracked > 0) return params.min_tracked;
  const DynamicThresholdParams& dt =
      params.detector.kind == DetectorKind::slipd ? params.detector.slipd_threshold : params.detector.dynamic_threshold;
  return count_range_for(dt, image.cols, image.rows).hi;
}

std::uint64_t pyramid_pixel_count(const cv::Mat& image, int levels) {
  std::uint64_t total = 0;
  std::uint64_t w = static_cast<std::uint64_t>(image.cols);
  std::uint64_t h = static_cast<std::uint64_t>(image.rows);
  for (int level = 0; level <= levels; ++level) {
    total += w * h;
    w = (w + 1) / 2;  // cv::pyrDown's output size
    h = (h + 1) / 2;
  }
  return total;
}

std::vector<cv::Point2f> detect_points(const cv::Mat& image, const VoParams& params, VoState& state,
                                       VoStepResult& result) {
  const DetectorStep step = detect_keypoints(image, params.detector, state.detector);
  result.redetected = true;
  result.detected = step.detection.keypoints.size();
  result.detector_threshold = step.threshold_used;
  result.work.detector += step.detection.work;
  std::vector<cv::Point2f> points;
  cv::KeyPoint::convert(step.detection.keypoints, points);
  return points;
}

}  // namespace

VoStepResult vo_step(VoState& state, const cv::Mat& image, double scale, const VoParams& params,
                     const GroundPlaneCue* ground) {
  if (image.empty() || image.type() != CV_8UC1) throw std::invalid_argument("vo_step: expected a non-empty 8-bit single-channel image");
  if (state.started && image.size() != state.previous_image.size()) {
    throw std::invalid_argument("vo_step: frame size differs from the previous frame");
  }
  if (!std::isfinite(scale) || scale < 0.0) throw std::invalid_argument("vo_step: scale must be a finite number >= 0");

  VoStepResult result;
  cv::Mat current = image.clone();
  const int window_side = klt_window_for(params.klt, params.detector.kind);
  const cv::Size window(window_side, window_side);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(current, pyramid, window, params.klt.pyramid_levels, true);
  result.work.tracker.pyramid_pixels = pyramid_pixel_count(current, params.klt.pyramid_levels);

  std::vector<cv::Point2f> points;
  if (!state.started) {
    points = detect_points(current, params, state, result);
    state.started = true;
  } else {
    std::vector<cv::Point2f> tracked_points;
    std::vector<unsigned char> status;
    std::vector<float> error;
    if (!state.previous_points.empty()) {
      if (params.klt.tracker == KltTracker::opencv) {
        const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, params.klt.max_iterations,
                                        params.klt.epsilon);
        cv::calcOpticalFlowPyrLK(state.previous_pyramid, pyramid, state.previous_points, tracked_points, status, error,
                                 window, params.klt.pyramid_levels, criteria);
      } else {
        LkTrackParams lk;
        lk.window = window_side;
        lk.max_iterations = params.klt.max_iterations;
        lk.epsilon = params.klt.epsilon;
        LkTracks tracks = track_pyramidal_lk(state.previous_pyramid, pyramid, state.previous_points,
                                             params.klt.pyramid_levels, lk);
        tracked_points = std::move(tracks.points);
        status = std::move(tracks.found);
        error = std::move(tracks.error);
      }
      const auto n = static_cast<std::uint64_t>(state.previous_points.size());
      result.work.tracker.points = n;
      result.work.tracker.window_pixel_visits = n * static_cast<std::uint64_t>(params.klt.pyramid_levels + 1) *
                                                static_cast<std::uint64_t>(window_side * window_side) *
                                                static_cast<std::uint64_t>(1 + params.klt.max_iterations);
    }
    std::vector<cv::Point2f> previous_kept;
    for (std::size_t i = 0; i < tracked_points.size(); ++i) {
      const cv::Point2f& p = tracked_points[i];
      const bool too_different = params.klt.max_error > 0.0 && static_cast<double>(error[i]) > params.klt.max_error;
      if (!status[i] || too_different || p.x < 0.0f || p.y < 0.0f || p.x > static_cast<float>(current.cols - 1) ||
          p.y > static_cast<float>(current.rows - 1)) {
        continue;
      }
      previous_kept.push_back(state.previous_points[i]);
      points.push_back(p);
    }
    result.tracked = points.size();

    if (points.size() >= params.min_inliers) {
      cv::Mat inlier_mask;
      // USAC (OpenCV's universal RANSAC) with local optimisation and a final least-squares
      // polish: plain cv::RANSAC returns the best minimal-sample model unrefined, which at
      // 128 x 128 put the translation direction several degrees off. Seeded explicitly.
      cv::UsacParams usac;
      usac.confidence = params.ransac.confidence;
      usac.threshold = params.ransac.threshold_px;
      usac.maxIterations = params.ransac.max_iterations;
      usac.randomGeneratorState = static_cast<int>(params.ransac.seed);
      usac.isParallel = false;
      const cv::Mat k(params.camera.matrix());
      const cv::Mat essential = cv::findEssentialMat(points, previous_kept, k, k, cv::noArray(), cv::noArray(),
                                                     inlier_mask, usac);
      const auto n = static_cast<std::uint64_t>(points.size());
      result.work.ransac.points = n;
      if (essential.rows == 3 && essential.cols == 3) {
        const double ransac_inliers = static_cast<double>(cv::countNonZero(inlier_mask));
        result.work.ransac.hypotheses = ransac_hypotheses(params.ransac.confidence, 1.0 - ransac_inliers / static_cast<double>(n),
                                                          5, params.ransac.max_iterations);
        result.work.ransac.residual_evaluations = result.work.ransac.hypotheses * n;
        // points1 = current, points2 = previous: X_previous = R X_current + t, so (R, t) is the
        // current camera's pose in the previous camera's frame.
        const RelativePose recovered = recover_relative_pose(essential, points, previous_kept, params.camera, inlier_mask);
        result.work.ransac.triangulations = recovered.triangulations;
        result.inliers = recovered.inliers;
        if (ground != nullptr && result.inliers >= params.min_inliers) {
          const GroundPlaneFit fit = fit_ground_plane(recovered, points, previous_kept, params.camera, inlier_mask, *ground,
                                                      params.ground_plane);
          result.work.ground_plane += fit.work;
          if (fit.scale) {
            const double a = params.ground_plane.smoothing;
            state.ground_scale = state.ground_scale ? a * *state.ground_scale + (1.0 - a) * *fit.scale : *fit.scale;
          }
          result.ground_plane = fit;
        }
        // With the floor's scale, a frame whose camera only turned still turns the pose: by the
        // robot's measured rotation when the cue has it (the essential matrix of a turn on the
        // spot is degenerate, its rotation unreliable), else by the recovered one.
        const bool turned_only = ground != nullptr && result.ground_plane && !result.ground_plane->moved;
        if (ground != nullptr) scale = turned_only ? 0.0 : state.ground_scale.value_or(0.0);
        result.scale = scale;
        if (result.inliers >= params.min_inliers && (scale > params.min_scale || turned_only)) {
          const cv::Matx33d& rotation =
              turned_only && ground->previous_from_current ? *ground->previous_from_current : recovered.rotation;
          Pose relative = Pose::Identity();
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) relative.linear()(r, c) = rotation(r, c);
            relative.translation()(r) = scale * recovered.translation(r);
          }
          result.relative = relative;
          state.pose = state.pose * relative;
          result.pose_updated = true;
        }
      }
    }
    if (points.size() < redetect_threshold(params, current)) points = detect_points(current, params, state, result);
  }

  state.previous_image = current;
  state.previous_pyramid = std::move(pyramid);
  state.previous_points = std::move(points);
  ++state.frame_index;
  result.pose = state.pose;
  return result;
}

Trajectory run_visual_odometry(const std::vector<cv::Mat>& images, const std::vector<double>& scales,
                               const VoParams& params, VoStepWork* total) {
  if (scales.size() != images.size()) throw std::invalid_argument("run_visual_odometry: one scale per image is required");
  const auto problems = params.validate();
  if (!problems.empty()) throw std::invalid_argument("run_visual_odometry: " + problems.front());
  VoState state = initial_vo_state(params);
  Trajectory trajectory;
  trajectory.reserve(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    const VoStepResult step = vo_step(state, images[i], scales[i], params);
    trajectory.push_back(step.pose);
    if (total != nullptr) *total += step.work;
  }
  return trajectory;
}

}  // namespace mite::navigate
