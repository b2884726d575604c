#include "scenarios/config/read_world.hpp"

#include <cmath>

#include "scenarios/config/read_cards.hpp"
#include "scenarios/config/read_duration.hpp"
#include "scenarios/config/read_camera.hpp"

namespace mite::scenarios {
namespace {

constexpr std::size_t kMaxObstacles = 100000;

}  // namespace

sim::Shape read_shape(ObjectReader shape) {
  sim::Shape s;
  const std::string kind = shape.choice("kind", "box", {"box", "sphere", "cylinder", "capsule"});
  if (kind == "box") {
    s.kind = sim::ShapeKind::box;
    s.size = shape.vector3("size_m", s.size, Range::positive());
  } else {
    s.kind = kind == "sphere" ? sim::ShapeKind::sphere : kind == "cylinder" ? sim::ShapeKind::cylinder : sim::ShapeKind::capsule;
    s.radius = shape.number("radius_m", s.radius, Range::positive());
    if (kind != "sphere") s.length = shape.number("length_m", s.length, Range::positive());
  }
  shape.finish();
  return s;
}

sim::Surface read_surface(ObjectReader surface, const sim::Surface& fallback) {
  sim::Surface s;
  s.friction = surface.number("friction", fallback.friction, Range::closed(0.0, 100.0));
  s.restitution = surface.number("restitution", fallback.restitution, Range::closed(0.0, 1.0));
  surface.finish();
  return s;
}

namespace {

Eigen::Quaterniond quaternion_from_rpy_deg(const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d r = rpy_deg * (M_PI / 180.0);
  return Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX());
}

}  // namespace

sim::Pose read_pose(ObjectReader& o) {
  sim::Pose p;
  p.position = o.vector3("position_m", Eigen::Vector3d::Zero(), Range::closed(-1e6, 1e6));
  p.orientation = quaternion_from_rpy_deg(o.vector3("rpy_deg", Eigen::Vector3d::Zero(), Range::closed(-360.0, 360.0)));
  return p;
}

void read_world(ObjectReader& root, ScenarioConfig& c, InputFiles& files, Problems& problems) {
  ObjectReader physics = root.object("physics");
  c.physics.dt = read_duration(physics, "dt_s", 1e-3, Range::left_open(1e-7, 0.1), false);
  c.physics.gravity = physics.vector3("gravity_m_s2", c.physics.gravity, Range::closed(-1000.0, 1000.0));
  c.physics.solver_iterations = static_cast<int>(physics.integer("solver_iterations", 20, 1, 1000));
  c.physics.max_speed_m_s = physics.number("max_speed_m_s", 1000.0, Range::positive());
  c.physics.max_contacts_per_pair = static_cast<int>(physics.integer("max_contacts_per_pair", 8, 1, 64));
  physics.finish();
  c.physics.seed = c.seed;

  ObjectReader world = root.object("world");
  ObjectReader ground = world.object("ground");
  c.physics.ground = ground.boolean("enabled", true);
  c.physics.ground_surface = read_surface(ground.object("surface"), sim::Surface{});
  c.ground_appearance = read_appearance(ground.object("appearance"), AppearanceConfig{}, files, problems);
  c.ground_extent_m = ground.number("extent_m", c.ground_extent_m, Range::left_open(0.0, 1e5));
  ground.finish();
  ArrayReader obstacles = world.array("obstacles", kMaxObstacles);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    ObjectReader o = obstacles.object(i);
    sim::ObstacleSpec spec;
    spec.name = o.string("name", "obstacle" + std::to_string(i));
    spec.shape = read_shape(o.object("shape"));
    spec.pose = read_pose(o);
    spec.surface = read_surface(o.object("surface"), sim::Surface{});
    AppearanceConfig obstacle_look;
    obstacle_look.texture = "random_tiles";
    obstacle_look.texture_period_m = 0.05;
    c.obstacle_appearance.push_back(read_appearance(o.object("appearance"), obstacle_look, files, problems));
    o.finish();
    c.obstacles.push_back(spec);
  }
  c.cards = read_cards(world.array("cards", 100000), files, problems);
  world.finish();
}

}  // namespace mite::scenarios
