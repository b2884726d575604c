#pragma once
// Pyramidal Lucas-Kanade point tracking (Bouguet's algorithm, as OpenCV's calcOpticalFlowPyrLK
// runs it): for each point, from the coarsest level down, a window of the previous image is
// matched in the next image by Gauss-Newton steps on the patch difference.
//
// Why mite has its own: OpenCV 4.6 works through a window row eight pixels at a time and the
// rest one by one, so a 15-wide window costs twice a 16-wide one. Here every row runs in
// eight-pixel SIMD chunks (SSE2, and two chunks at a time with AVX2 where the CPU has it for
// the search iterations), the last chunk overlapping the one before it with the repeated
// columns masked, so every window side costs its chunks and nothing more.
//
// The arithmetic is OpenCV's (14-bit fixed-point bilinear weights, grey levels in 1/32 units,
// Scharr derivatives from the pyramid), except that the window sums (the gradient matrix, the
// mismatch vector and the patch error) are summed exactly in integers, where OpenCV adds them
// in floats in an order that depends on its SIMD width. So the result does not depend on the
// kernel either: the AVX2, SSE2 and scalar kernels give the very same bits (tested), and it
// agrees with OpenCV's to the rounding of those float sums.
#include <opencv2/core.hpp>

#include <vector>

namespace mite::navigate {

enum class LkKernels { fastest, sse2, scalar };

struct LkTrackParams {
  int window = 21;         // square window side, pixels, 3 to 101
  int max_iterations = 30; // per level, clamped to [0, 100] as OpenCV does
  double epsilon = 0.01;   // stop when a step is at most this long, pixels (clamped to [0, 10])
  // A point whose window's gradient matrix has a smaller eigenvalue (per pixel, in OpenCV's
  // units) is lost: its patch has no texture to track.
  float min_eigenvalue = 1e-4f;
  // Which kernels run: the fastest this CPU has (AVX2 where present, else SSE2), SSE2, or the
  // scalar reference. All give the same results; the choice is for tests and for checking.
  LkKernels kernels = LkKernels::fastest;
};

struct LkTracks {
  std::vector<cv::Point2f> points;  // where each point went (meaningless where !found)
  std::vector<unsigned char> found;
  // Mean absolute grey-level difference between the point's window in the previous image and
  // in the next at the found position (0-255), as OpenCV's `err` without
  // OPTFLOW_LK_GET_MIN_EIGENVALS; 0 for points lost before the finest level's search.
  std::vector<float> error;
};

// Tracks `points` of the previous image into the next. Both pyramids are as
// cv::buildOpticalFlowPyramid builds them with derivatives (image, derivative, image, ... for
// each level) with a window of at least params.window; the previous pyramid's derivatives are
// used. Levels above `max_level` or beyond either pyramid are not used. Throws
// std::invalid_argument on pyramids of another layout or with a too-narrow border.
LkTracks track_pyramidal_lk(const std::vector<cv::Mat>& previous_pyramid, const std::vector<cv::Mat>& next_pyramid,
                            const std::vector<cv::Point2f>& points, int max_level, const LkTrackParams& params);

}  // namespace mite::navigate
