#pragma once
// Where a primitive can appear in an image, without rasterising it: the label pass costs as much
// as a frame, and a caller that only needs "does something cover at least N pixels" (the
// classifier's trigger) can skip it when no candidate can, or draw it only where a card can be.
// The renderer skips primitives that cannot reach the image at all.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>

#include "render/camera.hpp"
#include "render/scene.hpp"

namespace mite::render {

// Pixel columns x0..x1 and rows y0..y1, inclusive, row 0 at the top of the image.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  std::uint64_t pixels() const;
  PixelBox united(const PixelBox& other) const;  // the smallest box holding both
};

// The pixels `primitive` can cover in an image from `camera` at `world_from_camera`, occlusion
// ignored: the pixel centres inside the bounding rectangle of its bounding box's projected
// corners, padded by one pixel for rasterisation ties; nullopt when the box is wholly behind the
// near plane or outside the image; the whole image when it straddles the near plane (the
// projection of such a box is unbounded). Every pixel the label pass gives the primitive lies
// inside it.
std::optional<PixelBox> covered_box(const Primitive& primitive, const CameraParams& camera,
                                    const Eigen::Isometry3d& world_from_camera);

// An upper bound on the pixels `primitive` covers: the pixels of its covered_box, 0 without one.
std::uint64_t max_pixels_covered(const Primitive& primitive, const CameraParams& camera,
                                 const Eigen::Isometry3d& world_from_camera);

// False only when every corner of the primitive's bounding box lies outside one and the same
// plane of the view volume of `clip_from_object` (GL clip coordinates, -w <= x, y, z <= w), by a
// margin far above float rounding: then no fragment of it can be drawn, and skipping it changes
// no pixel.
bool may_reach_view(const Primitive& primitive, const Eigen::Matrix4d& clip_from_object);

}  // namespace mite::render
