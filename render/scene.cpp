#include "render/scene.hpp"

#include <cmath>
#include <string>

namespace mite::render {

namespace {

void check_positive_dimension(sim::Problems& problems, const char* axis, double value) {
  sim::require_above(problems, std::string("dimensions/") + axis, value, 0.0);
}

void check_pose(sim::Problems& problems, const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) {
    problems.push_back("world_from_object: expected finite numbers");
    return;
  }
  const Eigen::Matrix3d r = pose.linear();
  // A pose must be a rotation: scaling belongs in `dimensions`, and a mirror would flip normals.
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      r.determinant() < 0.0)
    problems.push_back("world_from_object: expected a rotation (orthonormal, determinant +1)");
}

sim::Problems validate_material(const Material& material, std::size_t texture_count) {
  sim::Problems problems;
  const char* channel_names[] = {"colour/0", "colour/1", "colour/2"};
  for (int c = 0; c < 3; ++c)
    sim::require_in(problems, channel_names[c], material.colour[c], 0.0, 1.0);
  sim::require_int_in(problems, "texture", material.texture, -1,
                  static_cast<long long>(texture_count) - 1);
  sim::require_in(problems, "texture_period_m", material.texture_period_m, 0.0, 1e6);
  return problems;
}

}  // namespace

sim::Problems Primitive::validate(std::size_t texture_count) const {
  sim::Problems problems;
  check_pose(problems, world_from_object);
  switch (shape) {
    case Shape::box:
      check_positive_dimension(problems, "0", dimensions.x());
      check_positive_dimension(problems, "1", dimensions.y());
      check_positive_dimension(problems, "2", dimensions.z());
      break;
    case Shape::sphere:
      check_positive_dimension(problems, "0", dimensions.x());
      break;
    case Shape::cylinder:
      check_positive_dimension(problems, "0", dimensions.x());
      check_positive_dimension(problems, "2", dimensions.z());
      break;
    case Shape::capsule:
      check_positive_dimension(problems, "0", dimensions.x());
      sim::require_in(problems, "dimensions/2", dimensions.z(), 0.0, 1e6);
      break;
    case Shape::card:
      check_positive_dimension(problems, "1", dimensions.y());
      check_positive_dimension(problems, "2", dimensions.z());
      break;
    case Shape::plane:
      check_positive_dimension(problems, "0", dimensions.x());
      check_positive_dimension(problems, "1", dimensions.y());
      break;
  }
  const sim::Problems material_problems = validate_material(material, texture_count);
  if (!material_problems.empty()) sim::append_nested(problems, "material", material_problems);
  return problems;
}

sim::Problems Lighting::validate() const {
  sim::Problems problems;
  if (!direction_to_light.allFinite() || direction_to_light.norm() == 0.0)
    problems.push_back("direction_to_light: expected a finite non-zero vector");
  sim::require_in(problems, "ambient", ambient, 0.0, 1.0);
  sim::require_in(problems, "diffuse", diffuse, 0.0, 1.0);
  return problems;
}

namespace {
sim::Problems validate_texture(const Image& texture) {
  sim::Problems problems;
  if (texture.channels != 1 && texture.channels != 3)
    problems.push_back("channels: expected 1 or 3, got " + std::to_string(texture.channels));
  sim::require_int_in(problems, "width", texture.width, 1, 8192);
  sim::require_int_in(problems, "height", texture.height, 1, 8192);
  if (problems.empty() && texture.pixels.size() != static_cast<std::size_t>(texture.width) *
                                                        texture.height * texture.channels)
    problems.push_back("pixels: size does not match width x height x channels");
  return problems;
}
}  // namespace

// Runs before every frame, so the names of entries are only built when something is wrong.
sim::Problems Scene::validate() const {
  sim::Problems problems;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const sim::Problems inner = primitives[i].validate(textures.size());
    if (!inner.empty()) sim::append_nested(problems, "primitives/" + std::to_string(i), inner);
  }
  for (std::size_t i = 0; i < textures.size(); ++i) {
    if (textures[i] == nullptr) {
      problems.push_back("textures/" + std::to_string(i) + ": expected an image, got none");
      continue;
    }
    const sim::Problems inner = validate_texture(*textures[i]);
    if (!inner.empty()) sim::append_nested(problems, "textures/" + std::to_string(i), inner);
  }
  sim::append_nested(problems, "lighting", lighting.validate());
  for (int c = 0; c < 3; ++c)
    if (!(background[c] >= 0.0f && background[c] <= 1.0f))
      sim::require_in(problems, "background/" + std::to_string(c), background[c], 0.0, 1.0);
  return problems;
}

namespace {
Primitive make_primitive(Shape shape, const Eigen::Isometry3d& pose,
                         const Eigen::Vector3d& dimensions, const Material& material,
                         std::uint32_t object_id, std::uint32_t class_id) {
  Primitive primitive;
  primitive.shape = shape;
  primitive.world_from_object = pose;
  primitive.dimensions = dimensions;
  primitive.material = material;
  primitive.object_id = object_id;
  primitive.class_id = class_id;
  return primitive;
}
}  // namespace

Primitive make_box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& edge_lengths,
                   const Material& material, std::uint32_t object_id, std::uint32_t class_id) {
  return make_primitive(Shape::box, pose, edge_lengths, material, object_id, class_id);
}

Primitive make_sphere(const Eigen::Isometry3d& pose, double radius, const Material& material,
                      std::uint32_t object_id, std::uint32_t class_id) {
  return make_primitive(Shape::sphere, pose, {radius, radius, radius}, material, object_id,
                        class_id);
}

Primitive make_cylinder(const Eigen::Isometry3d& pose, double radius, double length,
                        const Material& material, std::uint32_t object_id,
                        std::uint32_t class_id) {
  return make_primitive(Shape::cylinder, pose, {radius, radius, length}, material, object_id,
                        class_id);
}

Primitive make_capsule(const Eigen::Isometry3d& pose, double radius, double straight_length,
                       const Material& material, std::uint32_t object_id,
                       std::uint32_t class_id) {
  return make_primitive(Shape::capsule, pose, {radius, radius, straight_length}, material,
                        object_id, class_id);
}

Primitive make_card(const Eigen::Isometry3d& pose, double width, double height, int texture,
                    std::uint32_t object_id, std::uint32_t class_id) {
  Material material;
  material.colour = {1.0f, 1.0f, 1.0f};
  material.texture = texture;
  return make_primitive(Shape::card, pose, {0.0, width, height}, material, object_id, class_id);
}

Primitive make_plane(const Eigen::Isometry3d& pose, double extent_x, double extent_y,
                     const Material& material, std::uint32_t object_id) {
  return make_primitive(Shape::plane, pose, {extent_x, extent_y, 0.0}, material, object_id, 0);
}

}  // namespace mite::render
