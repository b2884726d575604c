#pragma once
// The physics world: a thin, deterministic wrapper over ODE. SI units throughout, z up.
// Determinism: contacts are generated in a fixed order of stable geometry ids (never in the
// order of ODE's spaces, which follows memory addresses), and ODE's process-wide random state,
// which dWorldQuickStep draws from, is saved and restored around every step of this world.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/numeric_divergence.hpp"
#include "sim/state_hash.hpp"
#include "sim/time.hpp"

struct dxWorld;
struct dxSpace;
struct dxBody;
struct dxGeom;
struct dxJointGroup;

namespace mite::sim {

enum class ShapeKind { box, sphere, cylinder, capsule };

struct Shape {
  ShapeKind kind = ShapeKind::box;
  Eigen::Vector3d size{0.1, 0.1, 0.1};  // box: full extents along x, y, z (m)
  double radius = 0.05;                 // sphere, cylinder, capsule (m)
  double length = 0.1;                  // cylinder, capsule: along the local z axis (m)
};

struct Surface {
  double friction = 0.8;     // Coulomb coefficient; a contact uses the geometric mean of the pair
  double restitution = 0.0;  // a contact uses the larger of the pair
};

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct BodySpec {
  std::string name;
  Shape shape;
  double mass_kg = 1.0;
  Pose pose;
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Surface surface;
};

struct ObstacleSpec {
  std::string name;
  Shape shape;
  Pose pose;
  Surface surface;
};

struct WorldParams {
  Time dt = kMillisecond;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  bool ground = true;  // the plane z = 0
  Surface ground_surface;
  int solver_iterations = 20;     // dWorldQuickStep iterations
  double erp = 0.2;               // ODE error reduction parameter (joint and contact stiffness)
  double cfm = 1e-10;             // ODE constraint force mixing (softness); ODE's double-precision default
  double max_speed_m_s = 1000.0;  // a body faster than this has diverged
  int max_contacts_per_pair = 8;
  std::uint64_t seed = 0;  // seeds ODE's internal random for this world
};

struct BodyState {
  Pose pose;
  Eigen::Vector3d linear_velocity;
  Eigen::Vector3d angular_velocity;
};

// Thrown when a body's state (position, orientation, velocities) is not finite or the body moves
// faster than WorldParams::max_speed_m_s.
class PhysicsDivergence : public NumericDivergence {
 public:
  PhysicsDivergence(const std::string& body, Time at, const std::string& what);
  const std::string& body() const { return body_; }
  Time at() const { return at_; }

 private:
  std::string body_;
  Time at_;
};

using BodyIndex = std::size_t;

// A body touching an obstacle (a geom added by World::add_obstacle, in the order added; the
// ground plane is not an obstacle) in the last step: one entry per touching pair, in the order
// the step generated its contacts. The robots' bump counts are read from these.
struct ObstacleContact {
  BodyIndex body = 0;
  std::size_t obstacle = 0;
  int points = 0;  // contact points ODE generated for the pair
};

// The seed of ODE's internal random (dRandSetSeed) for a world of scenario seed `seed`: the
// first draw of the named stream "ode" (sim/random.hpp), so that every bit of the 64-bit seed
// counts. ODE's generator is a 32-bit LCG (only the low 32 bits of its state matter), so the
// value is cut to 32 bits: two seeds share ODE's stream only by a 2^-32 chance, never by
// construction as when the seed's halves were folded together (1 and 2^32 collided).
unsigned long ode_random_seed(std::uint64_t seed);

class World {
 public:
  explicit World(const WorldParams& params);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  BodyIndex add_body(const BodySpec& spec);
  void add_obstacle(const ObstacleSpec& spec);

  // Advances by exactly one dt. Throws PhysicsDivergence.
  void step();

  Time time() const { return time_; }
  const WorldParams& params() const { return params_; }
  std::size_t body_count() const { return bodies_.size(); }
  const std::string& body_name(BodyIndex i) const { return bodies_.at(i).name; }
  BodyState body_state(BodyIndex i) const;
  void add_force(BodyIndex i, const Eigen::Vector3d& force_world_n);
  void add_torque(BodyIndex i, const Eigen::Vector3d& torque_world_nm);

  // The obstacle contacts of the last step (empty before the first).
  const std::vector<ObstacleContact>& obstacle_contacts() const { return obstacle_contacts_; }

  // The distance from `origin` along the unit vector `direction` to the first static surface
  // (the ground plane or an obstacle) within `max_length_m`; none if the ray meets nothing. Bodies
  // are not seen. A range sensor's ray (robots/altimeter.hpp); it does not change the world.
  std::optional<double> ray_distance(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_length_m) const;
  // How deep (m) `shape` placed at `pose` would sink into the obstacles: the largest contact
  // depth ODE gives against any of them, 0 when it touches none (the ground is not an
  // obstacle). A kinematic body, which ODE carries through walls, checks a step with it before
  // it takes the step.
  double obstacle_penetration_m(const Shape& shape, const Pose& pose) const;

  // Feeds every body's pose and velocities, in body order, into `hash`.
  void hash_state(StateHash& hash) const;

  // For robots that add joints and motors: the raw ODE handles.
  dxWorld* ode_world() { return world_; }
  dxBody* ode_body(BodyIndex i) { return bodies_.at(i).body; }

 private:
  struct Body {
    std::string name;
    dxBody* body;
    dxGeom* geom;
  };
  struct GeomInfo {
    std::uint32_t id;  // creation order: the stable key of the contact order
    Surface surface;
    std::optional<BodyIndex> body;         // a body's geom
    std::optional<std::size_t> obstacle;   // an obstacle's geom
  };
  static dxGeom* make_geom(const Shape& shape, dxSpace* space);
  void register_geom(dxGeom* geom, const Surface& surface, std::optional<BodyIndex> body = std::nullopt,
                     std::optional<std::size_t> obstacle = std::nullopt);
  void collide();
  std::optional<std::string> first_non_finite_body() const;
  void check_divergence() const;

  WorldParams params_;
  Time time_ = 0;
  unsigned long ode_random_state_;
  dxWorld* world_ = nullptr;
  dxSpace* static_space_ = nullptr;  // the ground and obstacles
  dxSpace* body_space_ = nullptr;    // the bodies' geoms
  dxJointGroup* contacts_ = nullptr;
  std::vector<Body> bodies_;
  std::vector<std::unique_ptr<GeomInfo>> geom_info_;
  std::vector<dxGeom*> static_geoms_;
  std::size_t obstacles_ = 0;
  std::vector<ObstacleContact> obstacle_contacts_;
};

}  // namespace mite::sim
