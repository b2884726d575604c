#pragma once
// What a camera sees, as plain data: primitives with world poses, sizes, surface and ids. The
// runner fills a Scene from the physics state at exposure time; the renderer never sees ODE.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/image.hpp"
#include "sim/problems.hpp"

namespace mite::render {

// Each shape is centred on its pose's origin; `dimensions` (metres) means, per shape:
//   box       full edge lengths along local x, y, z
//   sphere    x = radius
//   cylinder  x = radius, z = length along local z (caps included in the length)
//   capsule   x = radius, z = length of the straight part along local z (hemispheres added)
//   card      y = width along local y, z = height along local z; a flat quad in the local y-z
//             plane whose front faces +x. A viewer on the +x side, upright along +z, sees the
//             image once and unmirrored: column 0 at -y, row 0 (top) at +z.
//   plane     x, y = extents of a flat quad in the local x-y plane facing +z (the ground)
enum class Shape : std::uint8_t { box, sphere, cylinder, capsule, card, plane };

struct Material {
  // RGB in [0, 1], multiplied with the texture. Grey cameras see 0.299 R + 0.587 G + 0.114 B.
  Eigen::Vector3f colour{0.8f, 0.8f, 0.8f};
  int texture = -1;  // index into Scene::textures; -1 for an untextured surface
  // Metres per texture repeat on boxes, planes, spheres, cylinders and capsules; 0 stretches
  // one copy across each face. Cards always show their image once.
  double texture_period_m = 0.0;
};

struct Primitive {
  Shape shape = Shape::box;
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d dimensions{0.1, 0.1, 0.1};
  Material material;
  std::uint32_t object_id = 0;  // 0 is reserved for "no object" in the label image
  std::uint32_t class_id = 0;   // 0 is reserved for "no class"

  sim::Problems validate(std::size_t texture_count) const;
};

// One directional light plus ambient, evaluated per vertex (Gouraud) by fixed-function GL:
// shade = ambient + diffuse * max(0, n . direction_to_light), times the surface colour.
struct Lighting {
  Eigen::Vector3d direction_to_light{-0.4, 0.3, 1.0};  // world frame, need not be unit length
  double ambient = 0.35;
  double diffuse = 0.65;

  sim::Problems validate() const;
};

struct Scene {
  std::vector<Primitive> primitives;
  // Shared so that many scenes (one per exposure) reuse one upload; the renderer caches the GL
  // texture per image object and re-uploads only when an image it has not seen appears. An
  // image must not change while it is shared: give a new image a new shared_ptr.
  std::vector<std::shared_ptr<const Image>> textures;
  Lighting lighting;
  Eigen::Vector3f background{0.55f, 0.6f, 0.65f};  // colour where no primitive is seen

  // Problems name the offending entry: "primitives/3/dimensions: ...", "textures/0: ...".
  sim::Problems validate() const;
};

// Builders that fill the shape-specific meaning of `dimensions`.
Primitive make_box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& edge_lengths,
                   const Material& material, std::uint32_t object_id, std::uint32_t class_id = 0);
Primitive make_sphere(const Eigen::Isometry3d& pose, double radius, const Material& material,
                      std::uint32_t object_id, std::uint32_t class_id = 0);
Primitive make_cylinder(const Eigen::Isometry3d& pose, double radius, double length,
                        const Material& material, std::uint32_t object_id,
                        std::uint32_t class_id = 0);
Primitive make_capsule(const Eigen::Isometry3d& pose, double radius, double straight_length,
                       const Material& material, std::uint32_t object_id,
                       std::uint32_t class_id = 0);
Primitive make_card(const Eigen::Isometry3d& pose, double width, double height, int texture,
                    std::uint32_t object_id, std::uint32_t class_id);
Primitive make_plane(const Eigen::Isometry3d& pose, double extent_x, double extent_y,
                     const Material& material, std::uint32_t object_id);

}  // namespace mite::render
