#pragma once
// Dynamic Thresholding (paper, "Robust SLAM"): keep a detector's keypoint count inside an
// acceptable range by scaling its threshold after every detection — up by `up_rate` when the
// count is above the range, down by `down_rate` when below — clamped, carried frame to frame.
#include <cstddef>
#include <string>
#include <vector>

#include "sim/problems.hpp"

namespace mite::navigate {

struct CountRange {
  std::size_t lo = 0;
  std::size_t hi = 0;
};

struct DynamicThresholdParams {
  // Acceptable count range. When both are 0 the reference range is scaled by the image's pixel
  // count relative to the reference resolution (the paper's range is for KITTI, 1241 x 376).
  std::size_t count_lo = 0;
  std::size_t count_hi = 0;
  std::size_t reference_lo = 1000;
  std::size_t reference_hi = 2000;
  int reference_width = 1241;
  int reference_height = 376;
  double up_rate = 1.1;    // threshold factor when the count is above the range
  double down_rate = 0.9;  // threshold factor when the count is below the range
  double initial_threshold = 50.0;
  double min_threshold = 1.0;
  double max_threshold = 255.0;

  // Problems with the values, each naming the field; empty when valid.
  sim::Problems validate() const;
};

// Parameters for thresholding Leaky-SLIPD scores, which are trained towards N(0, 1).
DynamicThresholdParams slipd_dynamic_threshold_defaults();

// The acceptable range for an image of width x height.
CountRange count_range_for(const DynamicThresholdParams& params, int width, int height);

// The threshold to use on the next frame, given the count the current threshold produced.
double next_threshold(double threshold, std::size_t count, CountRange range,
                      const DynamicThresholdParams& params);

}  // namespace mite::navigate
