#pragma once
// Drawing a Scene through a pinhole camera: the image the sensor sees, and the label pass
// (object id, class id and optional depth per pixel) that is the ground truth behind it.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "render/camera.hpp"
#include "render/coverage_bound.hpp"
#include "render/image.hpp"
#include "render/scene.hpp"

namespace mite::render {

enum class PixelFormat : std::uint8_t {
  grey8,  // (77 R + 150 G + 29 B + 128) >> 8 of the rendered colour, an integer BT.601 luma
  rgb8,
};

// What an exposure did, counted, not priced (energy/ turns pixels read into joules).
struct ExposureCounts {
  std::uint64_t pixels_read = 0;  // width x height
};

// Renders `scene` seen from `world_from_camera` into `out` (resized; its storage is reused
// across calls, so a caller that keeps `out` allocates nothing per frame). Throws
// std::invalid_argument naming the field if the camera or the scene is invalid.
ExposureCounts render_image(const Scene& scene, const CameraParams& camera,
                            const Eigen::Isometry3d& world_from_camera, PixelFormat format,
                            Image& out);

// Per pixel, row-major, top row first.
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> object_id;  // 0 where no primitive is seen
  std::vector<std::uint32_t> class_id;   // 0 where no primitive is seen
  // Distance along the viewing direction (optical z) in metres, +infinity where no primitive
  // is seen; empty unless depth was requested.
  std::vector<float> depth_m;
};

// The label pass: flat, unlit, untextured ids, exact per pixel. Same geometry and rasterisation
// as render_image, so labels line up with the image pixel for pixel. With `within`, only the
// pixels inside it are drawn (each exactly as without it) and the others read as background: a
// caller that needs only the cards passes the union of their covered_box.
void render_labels(const Scene& scene, const CameraParams& camera,
                   const Eigen::Isometry3d& world_from_camera, bool with_depth, LabelImage& out,
                   const PixelBox* within = nullptr);

}  // namespace mite::render
