#pragma once
// Operation counts reported by the navigation algorithms. They are counts, never prices: only
// energy/ turns them into joules. Each field documents the rule used to count it.
#include <cstdint>

#include "sim/op_counts.hpp"

namespace mite::navigate {

// Work of one keypoint detection on one image.
struct DetectorWork {
  // Candidate centres examined (image pixels minus the detector's border).
  std::uint64_t pixels_tested = 0;
  // Threshold comparisons: FAST circle pixel vs centre, SLIPD leaky-ReLU sign tests and score
  // threshold tests.
  std::uint64_t comparisons = 0;
  // Multiply-accumulates (SLIPD: one per mask tap per candidate; FAST: none).
  std::uint64_t macs = 0;
  // Candidates that passed the detector's test before non-maximum suppression.
  std::uint64_t candidates = 0;
  // Neighbour comparisons made by non-maximum suppression (8 per candidate, an upper bound).
  std::uint64_t nms_comparisons = 0;

  DetectorWork& operator+=(const DetectorWork& other);
};

// Work of pyramidal Lucas-Kanade tracking of one frame pair.
struct TrackerWork {
  std::uint64_t points = 0;            // points submitted for tracking
  std::uint64_t pyramid_pixels = 0;    // pixels of the image pyramid built for the new frame
  // Upper bound of window-pixel visits: points x levels x window area x (1 + max iterations);
  // OpenCV does not report how many iterations each point actually took.
  std::uint64_t window_pixel_visits = 0;

  TrackerWork& operator+=(const TrackerWork& other);
};

// Work of the essential-matrix RANSAC and the pose recovery that follows it.
struct RansacWork {
  std::uint64_t points = 0;  // correspondences given to RANSAC
  // Minimal-sample hypotheses, reconstructed with the RANSAC stopping rule from the final inlier
  // ratio (capped at the iteration limit); USAC's local-optimisation steps are not included.
  std::uint64_t hypotheses = 0;
  // Sampson-error evaluations: hypotheses x points (one model per sample; the 5-point solver
  // can return up to 10, so this is a lower bound).
  std::uint64_t residual_evaluations = 0;
  // Depth solves of the cheirality test: 4 candidate poses x RANSAC inliers.
  std::uint64_t triangulations = 0;

  RansacWork& operator+=(const RansacWork& other);
};

// Work of the ground-plane scale fits (autonomy/navigate/ground_plane.hpp, whose counting rule
// ops() applies).
struct GroundPlaneWork {
  std::uint64_t rays = 0;                // correspondences tried
  std::uint64_t below_horizon = 0;       // of them, below the horizon: their parallax measured
  std::uint64_t with_parallax = 0;       // of those, with parallax: triangulated
  std::uint64_t heights = 0;             // positive depths, sorted and searched
  std::uint64_t search_comparisons = 0;  // per fit of n heights: n ceil(log2 n) + 2 n
  std::uint64_t fits = 0;                // fits made

  GroundPlaneWork& operator+=(const GroundPlaneWork& other);
  sim::OpCounts ops() const;
};

// Everything one visual-odometry step did.
struct VoStepWork {
  DetectorWork detector;
  TrackerWork tracker;
  RansacWork ransac;
  GroundPlaneWork ground_plane;  // with the ground-plane scale only

  VoStepWork& operator+=(const VoStepWork& other);
  // What energy/ prices, by the counting rule of docs/TASKS.md (fp32 throughout): detector MACs
  // as they are; Lucas-Kanade 2 MACs per window-pixel visit (the gradient-times-residual
  // products); 15 MACs per Sampson residual and 12 per cheirality triangulation; one
  // element-wise op per pyramid pixel built; the detector's and non-maximum suppression's
  // comparisons; and the ground-plane fits' own rule.
  sim::OpCounts ops() const;
};

inline DetectorWork& DetectorWork::operator+=(const DetectorWork& o) {
  pixels_tested += o.pixels_tested;
  comparisons += o.comparisons;
  macs += o.macs;
  candidates += o.candidates;
  nms_comparisons += o.nms_comparisons;
  return *this;
}

inline TrackerWork& TrackerWork::operator+=(const TrackerWork& o) {
  points += o.points;
  pyramid_pixels += o.pyramid_pixels;
  window_pixel_visits += o.window_pixel_visits;
  return *this;
}

inline RansacWork& RansacWork::operator+=(const RansacWork& o) {
  points += o.points;
  hypotheses += o.hypotheses;
  residual_evaluations += o.residual_evaluations;
  triangulations += o.triangulations;
  return *this;
}

inline VoStepWork& VoStepWork::operator+=(const VoStepWork& o) {
  detector += o.detector;
  tracker += o.tracker;
  ransac += o.ransac;
  ground_plane += o.ground_plane;
  return *this;
}

inline sim::OpCounts VoStepWork::ops() const {
  sim::OpCounts counts;
  counts.macs_fp32 = static_cast<std::int64_t>(detector.macs + 2 * tracker.window_pixel_visits +
                                               15 * ransac.residual_evaluations + 12 * ransac.triangulations);
  counts.elementwise_ops = static_cast<std::int64_t>(tracker.pyramid_pixels);
  counts.comparisons = static_cast<std::int64_t>(detector.comparisons + detector.nms_comparisons);
  counts += ground_plane.ops();
  return counts;
}

}  // namespace mite::navigate
