#pragma once
// How many pixels a primitive can cover at most, without rasterising it: the label pass costs
// as much as a frame, and a caller that only needs "does something cover at least N pixels"
// (the classifier's trigger) can skip it when no candidate can.
#include <Eigen/Geometry>
#include <cstdint>

#include "render/camera.hpp"
#include "render/scene.hpp"

namespace mite::render {

// An upper bound on the pixels `primitive` covers in an image from `camera` at
// `world_from_camera`, occlusion ignored: the pixel centres inside the bounding rectangle of its
// bounding box's projected corners, padded by one pixel for rasterisation ties; 0 when the box
// is wholly behind the near plane or outside the image; the whole image when it straddles the
// near plane (the projection of such a box is unbounded).
std::uint64_t max_pixels_covered(const Primitive& primitive, const CameraParams& camera,
                                 const Eigen::Isometry3d& world_from_camera);

}  // namespace mite::render
