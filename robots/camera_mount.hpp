#pragma once
// Where a camera sits on a robot. The renderer (render/camera.hpp) takes a world_from_camera
// pose whose camera frame is +x viewing direction, +y image left, +z image up; our robots'
// bodies are +x forward, +y left, +z up, so the identity mount at the body origin looks
// straight ahead, upright. A positive pitch tilts the view down (rotation about +y), a
// positive yaw turns it left.
#include <Eigen/Geometry>

#include "sim/problems.hpp"
#include "sim/world.hpp"

namespace mite::robots {

struct CameraMount {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // camera centre in the body frame
  double yaw_rad = 0.0;                                  // then, in order Rz(yaw) Ry(pitch) Rx(roll)
  double pitch_rad = 0.0;
  double roll_rad = 0.0;

  sim::Problems validate() const;
};

Eigen::Isometry3d body_from_camera(const CameraMount& mount);

// world_from_body * body_from_camera, ready for the renderer.
Eigen::Isometry3d world_from_camera(const sim::Pose& body_pose, const CameraMount& mount);

}  // namespace mite::robots
