#pragma once
// Leaky-SLIPD (Leaky Sparse Linear Interest Point Detector, paper "Unsupervised Keypoint
// Learning"): a sparse mask w over an n x n patch x scores a pixel as
//     f(w * x) = sum_j leaky_relu(w_j x_j),
// with x the patch intensities normalised to (I - 128) / 128. Keypoints are local maxima of the
// score map (3 x 3 non-maximum suppression) whose score exceeds a threshold.
#include <opencv2/core.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "autonomy/navigate/fast_detector.hpp"
#include "autonomy/navigate/op_counts.hpp"
#include "sim/problems.hpp"

namespace mite::navigate {

struct SlipdMask {
  int patch_size = 7;           // n, odd; the patch is centred on the scored pixel
  double leak = 0.01;           // slope of the leaky ReLU for negative inputs
  std::vector<double> weights;  // n * n, row-major

  std::size_t nonzero_count() const;
  // Problems with the values, each naming the field; empty when valid.
  sim::Problems validate() const;
};

// The normalised value of an 8-bit intensity.
inline double slipd_input(unsigned char intensity) { return (static_cast<double>(intensity) - 128.0) / 128.0; }

inline double leaky_relu(double z, double leak) { return z > 0.0 ? z : leak * z; }

// f(w * x) for one patch of n * n normalised values (row-major).
double slipd_score(const SlipdMask& mask, const float* patch);

// Scores of every pixel of an 8-bit single-channel image (CV_32F, same size). Pixels closer than
// patch_size / 2 to the border have no full patch and get -infinity. Adds its work to `work`
// when given: one MAC and one sign comparison per non-zero tap per scored pixel.
cv::Mat slipd_score_map(const cv::Mat& image, const SlipdMask& mask, DetectorWork* work = nullptr);

// Local maxima of the score map above `threshold`; each keypoint's response is its score.
KeypointDetection detect_slipd(const cv::Mat& image, const SlipdMask& mask, double threshold);

}  // namespace mite::navigate
