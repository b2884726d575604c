#include "autonomy/navigate/ground_plane.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mite::navigate {

sim::Problems GroundPlaneParams::validate() const {
  sim::Problems problems;
  if (!(min_depression_deg > 0.0 && min_depression_deg < 90.0))
    problems.push_back("min_depression_deg: expected a number in (0, 90)");
  if (!(band > 0.0 && band <= 1.0)) problems.push_back("band: expected a number in (0, 1]");
  if (min_points < 1) problems.push_back("min_points: expected an integer >= 1");
  if (!(smoothing >= 0.0 && smoothing < 1.0)) problems.push_back("smoothing: expected a number in [0, 1)");
  if (!(min_parallax_px >= 0.0 && std::isfinite(min_parallax_px))) problems.push_back("min_parallax_px: expected a number >= 0");
  return problems;
}

GroundPlaneWork& GroundPlaneWork::operator+=(const GroundPlaneWork& o) {
  rays += o.rays;
  below_horizon += o.below_horizon;
  with_parallax += o.with_parallax;
  heights += o.heights;
  search_comparisons += o.search_comparisons;
  fits += o.fits;
  return *this;
}

sim::OpCounts GroundPlaneWork::ops() const {
  sim::OpCounts counts;
  counts.macs_fp32 = static_cast<std::int64_t>(rays * kDepressionMacs + below_horizon * kParallaxMacs +
                                               with_parallax * (kTriangulationMacs + kHeightMacs) + heights);
  counts.elementwise_ops = static_cast<std::int64_t>(rays * kRayElementwiseOps + below_horizon * kParallaxElementwiseOps + fits);
  counts.comparisons = static_cast<std::int64_t>(rays * kDepressionComparisons + below_horizon * kParallaxComparisons +
                                                 with_parallax * kDepthComparisons + search_comparisons);
  return counts;
}

std::pair<std::size_t, std::size_t> densest_band(const std::vector<double>& heights, double band) {
  std::size_t best_first = 0, best_count = 0;
  std::size_t end = 0;
  for (std::size_t first = 0; first < heights.size(); ++first) {
    const double top = heights[first] * (1.0 + band);
    end = std::max(end, first);
    while (end < heights.size() && heights[end] <= top) ++end;
    if (end - first >= best_count) {  // >=: a tie goes to the larger heights
      best_count = end - first;
      best_first = first;
    }
  }
  return {best_first, best_count};
}

GroundPlaneFit fit_ground_plane(const RelativePose& pose, const std::vector<cv::Point2f>& points1,
                                const std::vector<cv::Point2f>& points2, const PinholeIntrinsics& camera,
                                const cv::Mat& mask, const GroundPlaneCue& cue, const GroundPlaneParams& params) {
  if (points1.size() != points2.size()) throw std::invalid_argument("fit_ground_plane: point lists differ in length");
  if (!mask.empty() && mask.total() != points1.size()) throw std::invalid_argument("fit_ground_plane: mask size differs");
  GroundPlaneFit fit;
  fit.work.fits = 1;
  const double sin_min = std::sin(params.min_depression_deg * std::numbers::pi / 180.0);
  const double sin2_min = sin_min * sin_min;
  const double min_parallax2 = params.min_parallax_px * params.min_parallax_px;
  const cv::Matx33d& turn = cue.previous_from_current ? *cue.previous_from_current : pose.rotation;
  std::vector<double> heights;
  heights.reserve(points1.size());
  for (std::size_t i = 0; i < points1.size(); ++i) {
    if (!mask.empty() && mask.ptr<unsigned char>()[i] == 0) continue;
    ++fit.work.rays;
    const cv::Vec3d ray1 = pixel_ray(points1[i], camera);
    const double down = cue.down.dot(ray1);
    if (down <= 0.0 || down * down < sin2_min * ray1.dot(ray1)) continue;
    ++fit.work.below_horizon;
    // The parallax: how far from where the rotation alone would have moved it the point was seen
    // in the previous frame. Without it the point's depth is noise.
    const cv::Vec3d rotated = turn * ray1;
    if (!(rotated(2) > 0.0)) continue;
    const double du = camera.fx * rotated(0) / rotated(2) + camera.cx - points2[i].x;
    const double dv = camera.fy * rotated(1) / rotated(2) + camera.cy - points2[i].y;
    if (du * du + dv * dv < min_parallax2) continue;
    ++fit.work.with_parallax;
    const std::optional<RayDepths> d = triangulate_depths(pose.rotation, pose.translation, ray1, pixel_ray(points2[i], camera));
    if (!d || d->depth1 <= 0.0 || d->depth2 <= 0.0) continue;
    heights.push_back(d->depth1 * down);
  }
  // Most points below the horizon without parallax: the camera only turned (or stood still), and
  // there is no baseline to scale.
  // No point below the horizon says nothing either way: the motion is taken as unknown, not nil.
  fit.moved = fit.work.below_horizon == 0 || 2 * fit.work.with_parallax > fit.work.below_horizon;
  if (!fit.moved) return fit;
  const std::uint64_t n = heights.size();
  fit.work.heights = n;
  fit.work.search_comparisons = n * static_cast<std::uint64_t>(std::bit_width(n > 1 ? n - 1 : 0)) + 2 * n;
  fit.heights = heights.size();
  if (heights.empty()) return fit;
  std::sort(heights.begin(), heights.end());
  const auto [first, count] = densest_band(heights, params.band);
  fit.floor_points = count;
  if (count < params.min_points) return fit;
  fit.floor_distance = heights[first + count / 2];
  fit.scale = cue.camera_height_m / fit.floor_distance;
  return fit;
}

}  // namespace mite::navigate
