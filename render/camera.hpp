#pragma once
// The pinhole camera model: intrinsics, clipping range, axis convention and projection.
//
// Axis convention. A camera pose is `world_from_camera`, the rigid transform taking points in
// the camera's body frame to the world. The camera body frame follows the robot convention:
// +x is the viewing direction, +y points to the left of the image, +z to the top of the image
// (so a camera mounted with identity on a robot whose +x is forward looks forward, upright).
// Projection uses the optical frame (OpenCV): x_o = -y_body (image right), y_o = -z_body (image
// down), z_o = +x_body (depth).
//
// Pixel convention (OpenCV/KITTI): pixel (u, v) has column u (rightwards) and row v (downwards,
// row 0 is the top row of the Image); integer coordinates are pixel centres, so the image spans
// [-0.5, width - 0.5] x [-0.5, height - 0.5] and a centred principal point is
// ((width - 1) / 2, (height - 1) / 2).  u = fx * x_o / z_o + cx,  v = fy * y_o / z_o + cy.
#include <Eigen/Geometry>
#include <optional>

#include "sim/problems.hpp"

namespace mite::render {

inline constexpr int kMaxImageSide = 4096;

struct PinholeIntrinsics {
  int width = 128;
  int height = 128;
  double fx = 64.0;  // focal length in pixels along image columns
  double fy = 64.0;  // focal length in pixels along image rows
  double cx = 63.5;  // principal point column
  double cy = 63.5;  // principal point row

  sim::Problems validate() const;
};

// Intrinsics from a horizontal field of view with square pixels and a centred principal point.
struct FieldOfView {
  int width = 128;
  int height = 128;
  double horizontal_deg = 90.0;

  sim::Problems validate() const;
};
// Throws std::invalid_argument (naming the field) if `fov` is invalid.
PinholeIntrinsics intrinsics_from_fov(const FieldOfView& fov);

struct CameraParams {
  PinholeIntrinsics intrinsics;
  double near_m = 0.005;  // nearest visible depth along the viewing direction
  double far_m = 50.0;    // farthest visible depth

  sim::Problems validate() const;  // intrinsics' problems are prefixed "intrinsics/"
};

// Rotation taking optical-frame vectors to camera-body-frame vectors (see the convention above).
Eigen::Matrix3d body_from_optical();

// The pixel a world point projects to by the pinhole formula, or nullopt when the point is not
// in front of the camera (depth <= 0). The pixel may lie outside the image.
std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& intrinsics,
                                       const Eigen::Isometry3d& world_from_camera,
                                       const Eigen::Vector3d& point_world);

// Column-major OpenGL projection matrix that maps eye coordinates (GL: x right, y up, looking
// down -z) so that rasterisation lands each point on the pixel `project` gives, with GL's
// bottom-up window rows flipped to our top-down rows. Near/far map to depth 0 and 1.
Eigen::Matrix4d gl_projection(const CameraParams& params);

// Column-major OpenGL modelview matrix (GL eye from world) for a camera pose.
Eigen::Matrix4d gl_view(const Eigen::Isometry3d& world_from_camera);

}  // namespace mite::render
