#pragma once
// Errors of an estimated trajectory against ground truth, pose i against pose i:
// - position_errors: the paper's metrics, mean Euclidean error and MSE (mean of the squared
//   Euclidean position error), on the raw trajectories;
// - absolute_trajectory_error: RMSE of positions after the Umeyama least-squares alignment of
//   the estimate onto the truth (with scale for monocular runs);
// - kitti_relative_error: the KITTI odometry benchmark's translational (%) and rotational
//   (deg/m) errors averaged over all sub-sequences of the given path lengths.
#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

#include "autonomy/navigate/trajectory.hpp"
#include "sim/problems.hpp"

namespace mite::navigate {

struct PositionErrors {
  double mean_euclidean = 0.0;
  double mse = 0.0;
  double rmse = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

// Throws std::invalid_argument when the trajectories differ in length or are empty.
PositionErrors position_errors(const Trajectory& estimate, const Trajectory& truth);

struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
};

// The similarity (rotation, translation and, if with_scale, scale) minimising
// sum |target_i - (s R source_i + t)|^2 (Umeyama 1991). Source points that all coincide (an
// estimate that never moved) get scale 1, no rotation and the centroid offset.
Similarity umeyama_alignment(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                             bool with_scale);

struct AbsoluteTrajectoryError {
  double rmse = 0.0;
  double mean = 0.0;
  double max = 0.0;
  Similarity alignment;  // maps the estimate onto the truth
};

AbsoluteTrajectoryError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& truth, bool with_scale);

struct RelativeErrorParams {
  std::vector<double> lengths = {100, 200, 300, 400, 500, 600, 700, 800};  // metres (KITTI's)
  std::size_t step = 10;  // first frames of sub-sequences are this many frames apart (KITTI's)

  // Problems with the values, each naming the field; empty when valid.
  sim::Problems validate() const;
};

struct RelativeError {
  double translation_percent = 0.0;  // mean translation error / length x 100
  double rotation_deg_per_m = 0.0;   // mean rotation angle error / length
  std::size_t segments = 0;          // sub-sequences averaged (0: trajectory shorter than every length)
};

RelativeError kitti_relative_error(const Trajectory& estimate, const Trajectory& truth,
                                   const RelativeErrorParams& params = {});

}  // namespace mite::navigate
