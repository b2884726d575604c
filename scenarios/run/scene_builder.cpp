#include "scenarios/run/scene_builder.hpp"

#include <memory>

#include "render/textures.hpp"
#include "sim/random.hpp"

namespace mite::scenarios {
namespace {

// A 128x128 seeded texture of the appearance's kind, or none.
int add_texture(render::Scene& scene, const AppearanceConfig& a, std::uint64_t seed, const std::string& stream) {
  if (a.texture == "none") return -1;
  if (a.texture == "file") {
    scene.textures.push_back(a.image);
    return static_cast<int>(scene.textures.size()) - 1;
  }
  sim::RandomStream rng(seed, stream);
  render::Image image;
  if (a.texture == "value_noise") image = render::value_noise(render::ValueNoiseParams{}, rng);
  else if (a.texture == "random_tiles") image = render::random_tiles(render::RandomTilesParams{}, rng);
  else if (a.texture == "checker") image = render::checker(render::CheckerParams{});
  else image = render::stripes(render::StripesParams{});
  scene.textures.push_back(std::make_shared<const render::Image>(std::move(image)));
  return static_cast<int>(scene.textures.size()) - 1;
}

render::Material material_of(render::Scene& scene, const AppearanceConfig& a, std::uint64_t seed, const std::string& stream) {
  render::Material m;
  m.colour = a.colour;
  m.texture = add_texture(scene, a, seed, stream);
  m.texture_period_m = a.texture_period_m;
  return m;
}

Eigen::Isometry3d isometry(const sim::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = pose.orientation.normalized().toRotationMatrix();
  t.translation() = pose.position;
  return t;
}

render::Primitive primitive_of(const sim::Shape& shape, const Eigen::Isometry3d& pose, const render::Material& m, std::uint32_t id) {
  switch (shape.kind) {
    case sim::ShapeKind::box: return render::make_box(pose, shape.size, m, id);
    case sim::ShapeKind::sphere: return render::make_sphere(pose, shape.radius, m, id);
    case sim::ShapeKind::cylinder: return render::make_cylinder(pose, shape.radius, shape.length, m, id);
    case sim::ShapeKind::capsule: return render::make_capsule(pose, shape.radius, shape.length, m, id);
  }
  return render::make_box(pose, shape.size, m, id);
}

// The shape a robot is drawn with: its main body (a walker's chassis, a quadrotor's frame box).
sim::Shape robot_shape(const RobotConfig& r) {
  sim::Shape s;
  s.kind = sim::ShapeKind::box;
  if (r.kind == "body") return r.body.shape;
  if (r.kind == "walker") s.size = {r.walker.body_length_m, r.walker.body_width_m, r.walker.body_height_m};
  else if (r.kind == "quadrotor") s.size = r.quadrotor.params.airframe.frame_size_m;
  else s.size = r.rig.body_size_m;
  return s;
}

}  // namespace

StaticScene build_static_scene(const ScenarioConfig& config) {
  StaticScene out;
  render::Scene& scene = out.scene;
  if (config.physics.ground) {
    const render::Material m = material_of(scene, config.ground_appearance, config.seed, "world/ground/texture");
    scene.primitives.push_back(render::make_plane(Eigen::Isometry3d::Identity(), config.ground_extent_m, config.ground_extent_m, m, out.ids.ground));
  }
  for (std::size_t i = 0; i < config.obstacles.size(); ++i) {
    const auto& o = config.obstacles[i];
    const render::Material m = material_of(scene, config.obstacle_appearance[i], config.seed, "world/obstacles/" + std::to_string(i) + "/texture");
    scene.primitives.push_back(primitive_of(o.shape, isometry(o.pose), m, out.ids.first_obstacle + static_cast<std::uint32_t>(i)));
  }
  out.ids.first_card = out.ids.first_obstacle + static_cast<std::uint32_t>(config.obstacles.size());
  for (std::size_t i = 0; i < config.cards.size(); ++i) {
    const CardConfig& card = config.cards[i];
    scene.textures.push_back(card.image);
    scene.primitives.push_back(render::make_card(isometry(card.pose), card.width_m, card.height_m,
                                                 static_cast<int>(scene.textures.size()) - 1,
                                                 out.ids.first_card + static_cast<std::uint32_t>(i),
                                                 static_cast<std::uint32_t>(card.label + 1)));
  }
  out.ids.first_robot = out.ids.first_card + static_cast<std::uint32_t>(config.cards.size());
  return out;
}

void compose_scene(const StaticScene& base, const ScenarioConfig& config, const sim::World& world,
                   const std::vector<sim::BodyIndex>& robot_bodies, std::size_t viewer, render::Scene& out) {
  out.primitives.assign(base.scene.primitives.begin(), base.scene.primitives.end());
  out.textures = base.scene.textures;
  out.lighting = base.scene.lighting;
  out.background = base.scene.background;
  for (std::size_t i = 0; i < robot_bodies.size(); ++i) {
    if (i == viewer) continue;
    const RobotConfig& r = config.robots[i];
    render::Material m;
    m.colour = Eigen::Vector3f(0.3f, 0.3f, 0.35f);  // robots are drawn dark grey, untextured
    out.primitives.push_back(primitive_of(robot_shape(r), isometry(world.body_state(robot_bodies[i]).pose), m,
                                          base.ids.first_robot + static_cast<std::uint32_t>(i)));
  }
}

}  // namespace mite::scenarios
