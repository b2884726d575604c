#include "autonomy/navigate/trajectory_metrics.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mite::navigate {

namespace {

void require_same_length(const Trajectory& estimate, const Trajectory& truth, const char* who) {
  if (estimate.empty() || estimate.size() != truth.size()) {
    throw std::invalid_argument(std::string(who) + ": trajectories must be non-empty and of equal length (got " +
                                std::to_string(estimate.size()) + " and " + std::to_string(truth.size()) + " poses)");
  }
}

}  // namespace

PositionErrors position_errors(const Trajectory& estimate, const Trajectory& truth) {
  require_same_length(estimate, truth, "position_errors");
  PositionErrors errors;
  errors.count = estimate.size();
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const double e = (estimate[i].translation() - truth[i].translation()).norm();
    sum += e;
    sum_sq += e * e;
    errors.max = std::max(errors.max, e);
  }
  const auto n = static_cast<double>(errors.count);
  errors.mean_euclidean = sum / n;
  errors.mse = sum_sq / n;
  errors.rmse = std::sqrt(errors.mse);
  return errors;
}

Similarity umeyama_alignment(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                             bool with_scale) {
  if (source.size() != target.size() || source.empty()) {
    throw std::invalid_argument("umeyama_alignment: point sets must be non-empty and of equal size");
  }
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(source.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(target.size()));
  for (std::size_t i = 0; i < source.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = source[i];
    dst.col(static_cast<Eigen::Index>(i)) = target[i];
  }
  Similarity similarity;
  // An estimate that never moved has no spread, and the scale's least-squares formula divides
  // by it. Any scale and rotation then map it to one point; the best is the truth's centroid:
  // scale 1, no rotation, the centroid offset.
  const Eigen::Vector3d source_centroid = src.rowwise().mean();
  if (with_scale && (src.colwise() - source_centroid).squaredNorm() == 0.0) {
    similarity.translation = dst.rowwise().mean() - source_centroid;
    return similarity;
  }
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, with_scale);
  const Eigen::Matrix3d sr = t.topLeftCorner<3, 3>();
  // The scale is the common column norm of s R.
  similarity.scale = with_scale ? sr.col(0).norm() : 1.0;
  similarity.rotation = sr / similarity.scale;
  similarity.translation = t.topRightCorner<3, 1>();
  return similarity;
}

AbsoluteTrajectoryError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& truth, bool with_scale) {
  require_same_length(estimate, truth, "absolute_trajectory_error");
  std::vector<Eigen::Vector3d> source, target;
  source.reserve(estimate.size());
  target.reserve(truth.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    source.push_back(estimate[i].translation());
    target.push_back(truth[i].translation());
  }
  AbsoluteTrajectoryError ate;
  ate.alignment = umeyama_alignment(source, target, with_scale);
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const double e = (ate.alignment.apply(source[i]) - target[i]).norm();
    sum += e;
    sum_sq += e * e;
    ate.max = std::max(ate.max, e);
  }
  const auto n = static_cast<double>(source.size());
  ate.mean = sum / n;
  ate.rmse = std::sqrt(sum_sq / n);
  return ate;
}

sim::Problems RelativeErrorParams::validate() const {
  sim::Problems problems;
  if (lengths.empty()) problems.push_back("lengths: expected at least one sub-sequence length");
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    if (!(lengths[i] > 0.0) || !std::isfinite(lengths[i])) {
      problems.push_back("lengths/" + std::to_string(i) + ": expected a finite number of metres > 0");
    }
  }
  if (step == 0) problems.push_back("step: expected an integer >= 1");
  return problems;
}

RelativeError kitti_relative_error(const Trajectory& estimate, const Trajectory& truth, const RelativeErrorParams& params) {
  require_same_length(estimate, truth, "kitti_relative_error");
  const auto problems = params.validate();
  if (!problems.empty()) throw std::invalid_argument("kitti_relative_error: " + problems.front());
  // Path length along the ground truth, as in the KITTI devkit.
  std::vector<double> distance(truth.size(), 0.0);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    distance[i] = distance[i - 1] + (truth[i].translation() - truth[i - 1].translation()).norm();
  }
  RelativeError result;
  double t_sum = 0.0, r_sum = 0.0;
  for (std::size_t first = 0; first < truth.size(); first += params.step) {
    for (double length : params.lengths) {
      std::size_t last = first;
      while (last < truth.size() && !(distance[last] > distance[first] + length)) ++last;
      if (last == truth.size()) continue;
      const Pose delta_truth = truth[first].inverse() * truth[last];
      const Pose delta_estimate = estimate[first].inverse() * estimate[last];
      const Pose error = delta_estimate.inverse() * delta_truth;
      const Eigen::Matrix3d r = error.linear();
      const double d = 0.5 * (r(0, 0) + r(1, 1) + r(2, 2) - 1.0);
      const double angle = std::acos(std::clamp(d, -1.0, 1.0));
      t_sum += error.translation().norm() / length;
      r_sum += angle / length;
      ++result.segments;
    }
  }
  if (result.segments > 0) {
    const auto n = static_cast<double>(result.segments);
    result.translation_percent = 100.0 * t_sum / n;
    result.rotation_deg_per_m = (r_sum / n) * 180.0 / std::numbers::pi;
  }
  return result;
}

}  // namespace mite::navigate
