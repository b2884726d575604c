#pragma once
// FAST-9/16 corners with a fixed threshold (OpenCV's detector) and a count of the work the
// segment test does.
//
// Counting rule: the counts are those of the reference scalar segment test, the one a
// microcontroller would run, not of OpenCV's SIMD code. For every interior pixel (3-pixel border
// excluded) the test compares circle pixels against centre +/- threshold in stages and stops at
// the first stage that rules the pixel out:
//   stage 1: circle pixels 0 and 8                    (2 comparisons)
//   stage 2: pixels 2, 10, 4, 12, 6, 14              (6 comparisons)
//   stage 3: pixels 1, 9, 3, 11, 5, 13, 7, 15         (8 comparisons)
//   arc scan, per surviving polarity: walk the 16 + 8 wrapped circle positions until 9
//   contiguous pixels pass (one comparison per position visited).
// Candidates passing the arc scan are counted; with non-maximum suppression each candidate
// adds its 8 neighbour comparisons.
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <string>
#include <vector>

#include "autonomy/navigate/op_counts.hpp"
#include "sim/problems.hpp"

namespace mite::navigate {

struct FastParams {
  int threshold = 50;  // paper: 50, chosen by cross-validation
  bool nonmax_suppression = true;
  bool count_work = true;  // run the counting pass (costs about one extra scalar FAST pass)

  // Problems with the values, each naming the field; empty when valid.
  sim::Problems validate() const;
};

struct KeypointDetection {
  std::vector<cv::KeyPoint> keypoints;
  DetectorWork work;
};

// FAST corners of an 8-bit single-channel image.
KeypointDetection detect_fast(const cv::Mat& image, const FastParams& params);

// The work of the scalar segment test on `image` at `threshold` (see the counting rule above).
// `candidates` equals the number of corners cv::FAST finds without non-maximum suppression.
DetectorWork count_fast_work(const cv::Mat& image, int threshold, bool nonmax_suppression);

}  // namespace mite::navigate
