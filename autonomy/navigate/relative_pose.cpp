#include "autonomy/navigate/relative_pose.hpp"

#include <opencv2/calib3d.hpp>

#include <array>
#include <stdexcept>

namespace mite::navigate {

RelativePose recover_relative_pose(const cv::Mat& essential, const std::vector<cv::Point2f>& points1,
                                   const std::vector<cv::Point2f>& points2, const PinholeIntrinsics& camera,
                                   const cv::Mat& mask, double distance_limit) {
  if (essential.rows != 3 || essential.cols != 3) throw std::invalid_argument("recover_relative_pose: essential matrix must be 3 x 3");
  if (points1.size() != points2.size()) throw std::invalid_argument("recover_relative_pose: point lists differ in length");
  if (!mask.empty() && mask.total() != points1.size()) throw std::invalid_argument("recover_relative_pose: mask size differs");

  cv::Mat r1, r2, t;
  cv::decomposeEssentialMat(essential, r1, r2, t);
  const cv::Matx33d ra(r1), rb(r2);
  const cv::Vec3d tt(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  // cv::recoverPose's candidate order: [R1 | t], [R2 | t], [R1 | -t], [R2 | -t].
  const std::array<cv::Matx33d, 4> rotations = {ra, rb, ra, rb};
  const std::array<cv::Vec3d, 4> translations = {tt, tt, -tt, -tt};

  std::vector<std::size_t> used;
  used.reserve(points1.size());
  for (std::size_t i = 0; i < points1.size(); ++i) {
    if (mask.empty() || mask.ptr<unsigned char>()[i] != 0) used.push_back(i);
  }
  std::vector<cv::Vec3d> rays1(used.size()), rays2(used.size());
  for (std::size_t k = 0; k < used.size(); ++k) {
    const cv::Point2f& a = points1[used[k]];
    const cv::Point2f& b = points2[used[k]];
    rays1[k] = pixel_ray(a, camera);
    rays2[k] = pixel_ray(b, camera);
  }

  RelativePose best;
  std::size_t best_count = 0;
  bool have_best = false;
  for (std::size_t c = 0; c < 4; ++c) {
    const cv::Matx33d& r = rotations[c];
    const cv::Vec3d& tc = translations[c];
    std::size_t count = 0;
    for (std::size_t k = 0; k < used.size(); ++k) {
      const std::optional<RayDepths> d = triangulate_depths(r, tc, rays1[k], rays2[k]);
      if (d && d->depth1 > 0.0 && d->depth1 < distance_limit && d->depth2 > 0.0 && d->depth2 < distance_limit) ++count;
    }
    if (!have_best || count > best_count) {
      have_best = true;
      best_count = count;
      best.rotation = r;
      best.translation = tc;
    }
  }
  best.inliers = best_count;
  best.triangulations = 4 * static_cast<std::uint64_t>(used.size());
  return best;
}

}  // namespace mite::navigate
