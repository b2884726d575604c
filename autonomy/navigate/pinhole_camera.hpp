#pragma once
// Pinhole intrinsics in pixels (no distortion: KITTI images are rectified, and so are ours).
#include <opencv2/core.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "sim/problems.hpp"

namespace mite::navigate {

struct PinholeIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  cv::Matx33d matrix() const { return {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0}; }

  // Problems with the values, each naming the field; empty when valid.
  sim::Problems validate() const {
    sim::Problems problems;
    sim::require_positive(problems, "fx", fx);
    sim::require_positive(problems, "fy", fy);
    sim::require_finite(problems, "cx", cx);
    sim::require_finite(problems, "cy", cy);
    return problems;
  }
};

}  // namespace mite::navigate
