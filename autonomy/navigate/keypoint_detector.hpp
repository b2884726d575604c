#pragma once
// The keypoint detector a scenario selects: `fast` (fixed threshold), `fast_dt` (FAST with
// Dynamic Thresholding) or `slipd` (Leaky-SLIPD, with Dynamic Thresholding on its score
// threshold unless turned off). The threshold state is carried from one detection to the next.
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "autonomy/navigate/dynamic_threshold.hpp"
#include "autonomy/navigate/fast_detector.hpp"
#include "autonomy/navigate/slipd.hpp"
#include "sim/problems.hpp"

namespace mite::navigate {

enum class DetectorKind { fast, fast_dt, slipd };

std::string_view to_string(DetectorKind kind);
std::optional<DetectorKind> parse_detector_kind(std::string_view name);

struct DetectorConfig {
  DetectorKind kind = DetectorKind::fast_dt;
  FastParams fast;                                // threshold used by `fast`; `fast_dt` starts
                                                  // from dynamic_threshold.initial_threshold
  DynamicThresholdParams dynamic_threshold;       // for `fast_dt`
  SlipdMask slipd_mask;                           // for `slipd`
  DynamicThresholdParams slipd_threshold = slipd_dynamic_threshold_defaults();
  bool slipd_dynamic_threshold = true;            // false: fixed slipd_threshold.initial_threshold

  // Problems with the values, each naming the field (with its sub-struct); empty when valid.
  sim::Problems validate() const;
};

struct DetectorState {
  double threshold = 0.0;  // threshold the next detection uses
};

DetectorState initial_detector_state(const DetectorConfig& config);

struct DetectorStep {
  KeypointDetection detection;
  double threshold_used = 0.0;
  CountRange range;  // the acceptable range (only meaningful with Dynamic Thresholding)
};

// Detects keypoints in `image` and advances `state` (Dynamic Thresholding).
DetectorStep detect_keypoints(const cv::Mat& image, const DetectorConfig& config, DetectorState& state);

}  // namespace mite::navigate
