#include "robots/camera_mount.hpp"

namespace mite::robots {

sim::Problems CameraMount::validate() const {
  sim::Problems problems;
  // A mount a metre off the body is a typo, not a design.
  for (int k = 0; k < 3; ++k) sim::require_in(problems, "position_m/" + std::to_string(k), position_m[k], -1.0, 1.0);
  sim::require_finite(problems, "yaw_rad", yaw_rad);
  sim::require_finite(problems, "pitch_rad", pitch_rad);
  sim::require_finite(problems, "roll_rad", roll_rad);
  return problems;
}

Eigen::Isometry3d body_from_camera(const CameraMount& mount) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(mount.position_m);
  t.rotate(Eigen::AngleAxisd(mount.yaw_rad, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(mount.pitch_rad, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(mount.roll_rad, Eigen::Vector3d::UnitX()));
  return t;
}

Eigen::Isometry3d world_from_camera(const sim::Pose& body_pose, const CameraMount& mount) {
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  world_from_body.translate(body_pose.position);
  world_from_body.rotate(body_pose.orientation.normalized());
  return world_from_body * body_from_camera(mount);
}

}  // namespace mite::robots
