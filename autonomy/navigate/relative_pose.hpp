#pragma once
// The relative pose encoded by an essential matrix: of its four (R, t) decompositions, the one
// that puts the most correspondences in front of both cameras (the cheirality test of
// cv::recoverPose, with the same candidate order and distance limit). Points are triangulated
// by a 2 x 2 least-squares solve for the two depths instead of cv::triangulatePoints' SVD per
// point, which made recoverPose the most expensive part of a 128 x 128 VO step.
#include <opencv2/core.hpp>

#include <cstddef>
#include <optional>
#include <vector>

#include "autonomy/navigate/pinhole_camera.hpp"

namespace mite::navigate {

// The two depths (z in each camera) of the point seen along ray1 in camera 1 and ray2 in camera 2
// (rays with z = 1) when X2 = R X1 + t: depth2 ray2 = depth1 R ray1 + t, solved by least squares
// in (depth1, depth2), 12 fp32 MACs (the 2 x 2 normal equations and Cramer's rule). None when the
// rays are parallel.
struct RayDepths {
  double depth1 = 0.0, depth2 = 0.0;
};
inline std::optional<RayDepths> triangulate_depths(const cv::Matx33d& r, const cv::Vec3d& t, const cv::Vec3d& ray1,
                                                   const cv::Vec3d& ray2) {
  const cv::Vec3d a = r * ray1;
  const double aa = a.dot(a), ab = a.dot(ray2), bb = ray2.dot(ray2);
  const double at = a.dot(t), bt = ray2.dot(t);
  const double det = ab * ab - aa * bb;
  if (det == 0.0) return std::nullopt;
  return RayDepths{(bb * at - ab * bt) / det, (ab * at - aa * bt) / det};
}

// A pixel's ray in the camera (z = 1).
inline cv::Vec3d pixel_ray(const cv::Point2f& p, const PinholeIntrinsics& camera) {
  return {(p.x - camera.cx) / camera.fx, (p.y - camera.cy) / camera.fy, 1.0};
}

struct RelativePose {
  cv::Matx33d rotation = cv::Matx33d::eye();  // X2 = R X1 + t (camera 1 to camera 2 coordinates)
  cv::Vec3d translation;                      // unit length
  std::size_t inliers = 0;                    // correspondences passing the cheirality test
  std::uint64_t triangulations = 0;           // depth solves made (4 per correspondence tried)
};

// `essential` relates points1 (camera 1) to points2 (camera 2): x2^T E x1 = 0. Only
// correspondences with a non-zero entry in `mask` (empty: all) are used; points triangulated
// farther than distance_limit (in units of the baseline) count as at infinity and fail.
RelativePose recover_relative_pose(const cv::Mat& essential, const std::vector<cv::Point2f>& points1,
                                   const std::vector<cv::Point2f>& points2, const PinholeIntrinsics& camera,
                                   const cv::Mat& mask = cv::Mat(), double distance_limit = 50.0);

}  // namespace mite::navigate
