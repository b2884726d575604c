#include "render/coverage_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mite::render {
namespace {

// Half-extents of the shape's local bounding box (see the shape table in scene.hpp).
Eigen::Vector3d half_extents(const Primitive& p) {
  const Eigen::Vector3d& d = p.dimensions;
  switch (p.shape) {
    case Shape::box: return d / 2.0;
    case Shape::sphere: return {d.x(), d.x(), d.x()};
    case Shape::cylinder: return {d.x(), d.x(), d.z() / 2.0};
    case Shape::capsule: return {d.x(), d.x(), d.z() / 2.0 + d.x()};
    case Shape::card: return {0.0, d.y() / 2.0, d.z() / 2.0};
    case Shape::plane: return {d.x() / 2.0, d.y() / 2.0, 0.0};
  }
  return d;
}

Eigen::Vector3d corner_of(const Eigen::Vector3d& h, int corner) {
  return {(corner & 1 ? 1.0 : -1.0) * h.x(), (corner & 2 ? 1.0 : -1.0) * h.y(), (corner & 4 ? 1.0 : -1.0) * h.z()};
}

}  // namespace

std::uint64_t PixelBox::pixels() const {
  if (x1 < x0 || y1 < y0) return 0;
  return static_cast<std::uint64_t>(x1 - x0 + 1) * static_cast<std::uint64_t>(y1 - y0 + 1);
}

PixelBox PixelBox::united(const PixelBox& other) const {
  if (pixels() == 0) return other;
  if (other.pixels() == 0) return *this;
  return {std::min(x0, other.x0), std::min(y0, other.y0), std::max(x1, other.x1), std::max(y1, other.y1)};
}

std::optional<PixelBox> covered_box(const Primitive& primitive, const CameraParams& camera,
                                    const Eigen::Isometry3d& world_from_camera) {
  const PinholeIntrinsics& k = camera.intrinsics;
  const PixelBox whole{0, 0, k.width - 1, k.height - 1};
  const Eigen::Matrix3d optical_from_body = body_from_optical().transpose();
  const Eigen::Isometry3d camera_from_object = world_from_camera.inverse() * primitive.world_from_object;
  const Eigen::Vector3d h = half_extents(primitive);

  double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo;
  double v_lo = u_lo, v_hi = -u_lo;
  int in_front = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d o = optical_from_body * (camera_from_object * corner_of(h, corner));
    if (o.z() < camera.near_m) continue;
    ++in_front;
    const double u = k.fx * o.x() / o.z() + k.cx;
    const double v = k.fy * o.y() / o.z() + k.cy;
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  if (in_front == 0) return std::nullopt;
  if (in_front < 8) return whole;
  // Pixel centres are at integer coordinates; one pixel of padding on every side.
  const double first_u = std::max(0.0, std::ceil(u_lo) - 1.0);
  const double last_u = std::min(static_cast<double>(k.width - 1), std::floor(u_hi) + 1.0);
  const double first_v = std::max(0.0, std::ceil(v_lo) - 1.0);
  const double last_v = std::min(static_cast<double>(k.height - 1), std::floor(v_hi) + 1.0);
  if (last_u < first_u || last_v < first_v) return std::nullopt;
  return PixelBox{static_cast<int>(first_u), static_cast<int>(first_v), static_cast<int>(last_u), static_cast<int>(last_v)};
}

std::uint64_t max_pixels_covered(const Primitive& primitive, const CameraParams& camera,
                                 const Eigen::Isometry3d& world_from_camera) {
  const auto box = covered_box(primitive, camera, world_from_camera);
  return box ? box->pixels() : 0;
}

bool may_reach_view(const Primitive& primitive, const Eigen::Matrix4d& clip_from_object) {
  const Eigen::Vector3d h = half_extents(primitive);
  // Bit i of `outside` set: every corner so far is beyond plane i (w - x, w + x, w - y, ...
  // negative by more than the margin). GL transforms and clips in float: a relative margin of
  // 1e-4 is hundreds of float roundings.
  unsigned outside = 0x3F;
  for (int corner = 0; corner < 8 && outside != 0; ++corner) {
    const Eigen::Vector4d c = clip_from_object * corner_of(h, corner).homogeneous();
    unsigned here = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double margin = 1e-4 * (std::abs(c.w()) + std::abs(c[axis])) + 1e-9;
      if (c.w() - c[axis] < -margin) here |= 1u << (2 * axis);
      if (c.w() + c[axis] < -margin) here |= 2u << (2 * axis);
    }
    outside &= here;
  }
  return outside == 0;
}

}  // namespace mite::render
