#include "autonomy/navigate/keypoint_detector.hpp"

#include <cmath>
#include <stdexcept>

namespace mite::navigate {

std::string_view to_string(DetectorKind kind) {
  switch (kind) {
    case DetectorKind::fast: return "fast";
    case DetectorKind::fast_dt: return "fast_dt";
    case DetectorKind::slipd: return "slipd";
  }
  return "unknown";
}

std::optional<DetectorKind> parse_detector_kind(std::string_view name) {
  if (name == "fast") return DetectorKind::fast;
  if (name == "fast_dt") return DetectorKind::fast_dt;
  if (name == "slipd") return DetectorKind::slipd;
  return std::nullopt;
}

sim::Problems DetectorConfig::validate() const {
  sim::Problems problems;
  switch (kind) {
    case DetectorKind::fast:
      sim::append_nested(problems, "fast", fast.validate());
      break;
    case DetectorKind::fast_dt:
      sim::append_nested(problems, "fast", fast.validate());
      sim::append_nested(problems, "dynamic_threshold", dynamic_threshold.validate());
      if (dynamic_threshold.max_threshold > 255.0) {
        problems.push_back("dynamic_threshold/max_threshold: FAST thresholds are at most 255");
      }
      break;
    case DetectorKind::slipd:
      sim::append_nested(problems, "slipd_mask", slipd_mask.validate());
      sim::append_nested(problems, "slipd_threshold", slipd_threshold.validate());
      break;
  }
  return problems;
}

DetectorState initial_detector_state(const DetectorConfig& config) {
  switch (config.kind) {
    case DetectorKind::fast: return {static_cast<double>(config.fast.threshold)};
    case DetectorKind::fast_dt: return {config.dynamic_threshold.initial_threshold};
    case DetectorKind::slipd: return {config.slipd_threshold.initial_threshold};
  }
  return {};
}

DetectorStep detect_keypoints(const cv::Mat& image, const DetectorConfig& config, DetectorState& state) {
  DetectorStep step;
  step.threshold_used = state.threshold;
  switch (config.kind) {
    case DetectorKind::fast: {
      step.detection = detect_fast(image, config.fast);
      step.threshold_used = config.fast.threshold;
      break;
    }
    case DetectorKind::fast_dt: {
      FastParams fast = config.fast;
      fast.threshold = static_cast<int>(std::lround(state.threshold));
      step.detection = detect_fast(image, fast);
      step.range = count_range_for(config.dynamic_threshold, image.cols, image.rows);
      state.threshold = next_threshold(state.threshold, step.detection.keypoints.size(), step.range,
                                       config.dynamic_threshold);
      break;
    }
    case DetectorKind::slipd: {
      step.detection = detect_slipd(image, config.slipd_mask, state.threshold);
      if (config.slipd_dynamic_threshold) {
        step.range = count_range_for(config.slipd_threshold, image.cols, image.rows);
        state.threshold = next_threshold(state.threshold, step.detection.keypoints.size(), step.range,
                                         config.slipd_threshold);
      }
      break;
    }
  }
  return step;
}

}  // namespace mite::navigate
