#include "render/camera.hpp"

#include <cmath>
#include <numbers>

namespace mite::render {

sim::Problems PinholeIntrinsics::validate() const {
  sim::Problems problems;
  sim::require_int_in(problems, "width", width, 1, kMaxImageSide);
  sim::require_int_in(problems, "height", height, 1, kMaxImageSide);
  sim::require_above(problems, "fx", fx, 0.0);
  sim::require_above(problems, "fy", fy, 0.0);
  sim::require_finite(problems, "cx", cx);
  sim::require_finite(problems, "cy", cy);
  return problems;
}

sim::Problems FieldOfView::validate() const {
  sim::Problems problems;
  sim::require_int_in(problems, "width", width, 1, kMaxImageSide);
  sim::require_int_in(problems, "height", height, 1, kMaxImageSide);
  if (!(horizontal_deg > 0.0 && horizontal_deg < 180.0))
    problems.push_back("horizontal_deg: expected a number in (0, 180), got " +
                       sim::format_number(horizontal_deg));
  return problems;
}

PinholeIntrinsics intrinsics_from_fov(const FieldOfView& fov) {
  sim::throw_if_any(fov.validate(), "field of view");
  const double half_angle = fov.horizontal_deg * std::numbers::pi / 360.0;
  // The image spans width pixels edge to edge, i.e. width / 2 pixels either side of centre.
  const double focal = 0.5 * fov.width / std::tan(half_angle);
  return PinholeIntrinsics{fov.width, fov.height, focal, focal, 0.5 * (fov.width - 1),
                           0.5 * (fov.height - 1)};
}

sim::Problems CameraParams::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "intrinsics", intrinsics.validate());
  sim::require_above(problems, "near_m", near_m, 0.0);
  if (std::isfinite(near_m) && near_m > 0.0)
    sim::require_above(problems, "far_m", far_m, near_m);
  return problems;
}

Eigen::Matrix3d body_from_optical() {
  Eigen::Matrix3d rotation;
  // Columns are the optical axes written in the body frame: x_o = -y_b, y_o = -z_b, z_o = x_b.
  rotation << 0, 0, 1,
             -1, 0, 0,
              0, -1, 0;
  return rotation;
}

std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& intrinsics,
                                       const Eigen::Isometry3d& world_from_camera,
                                       const Eigen::Vector3d& point_world) {
  const Eigen::Vector3d body = world_from_camera.inverse() * point_world;
  const Eigen::Vector3d optical = body_from_optical().transpose() * body;
  if (!(optical.z() > 0.0)) return std::nullopt;
  return Eigen::Vector2d(intrinsics.fx * optical.x() / optical.z() + intrinsics.cx,
                         intrinsics.fy * optical.y() / optical.z() + intrinsics.cy);
}

Eigen::Matrix4d gl_projection(const CameraParams& params) {
  const PinholeIntrinsics& k = params.intrinsics;
  const double w = k.width;
  const double h = k.height;
  const double n = params.near_m;
  const double f = params.far_m;
  // GL window x of pixel centre u is u + 0.5; the window row of image row v is h - (v + 0.5).
  // Solving x_ndc = 2 x_win / w - 1 and y_ndc = 2 y_win / h - 1 for the pinhole u, v with
  // x_o = x_eye, y_o = -y_eye, z_o = -z_eye gives the entries below.
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * k.fx / w;
  p(0, 2) = 1.0 - (2.0 * k.cx + 1.0) / w;
  p(1, 1) = 2.0 * k.fy / h;
  p(1, 2) = (2.0 * k.cy + 1.0) / h - 1.0;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0 * f * n / (f - n);
  p(3, 2) = -1.0;
  return p;
}

Eigen::Matrix4d gl_view(const Eigen::Isometry3d& world_from_camera) {
  // GL eye axes in the optical frame: x_e = x_o, y_e = -y_o, z_e = -z_o.
  Eigen::Matrix3d eye_from_optical = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Isometry3d eye_from_body = Eigen::Isometry3d::Identity();
  eye_from_body.linear() = eye_from_optical * body_from_optical().transpose();
  return (eye_from_body * world_from_camera.inverse()).matrix();
}

}  // namespace mite::render
