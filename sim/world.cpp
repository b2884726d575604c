#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <ode/ode.h>

#include "sim/random.hpp"

namespace mite::sim {
namespace {

std::once_flag ode_init_once;
// ODE's random state is process-wide: worlds stepping concurrently would race on it.
std::mutex ode_random_mutex;

// ODE reports an internal error (a failed assertion, e.g. normalising a NaN quaternion) through
// these handlers and calls abort() if they return. Throwing instead lets World::step turn a state
// that went non-finite inside ODE's own step into a PhysicsDivergence, like one found after it.
class OdeInternalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void throw_ode_error(int number, const char* format, va_list arguments) {
  char text[512];
  std::vsnprintf(text, sizeof text, format, arguments);
  throw OdeInternalError("ODE internal error " + std::to_string(number) + ": " + text);
}

void init_ode() {
  std::call_once(ode_init_once, [] {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    dSetErrorHandler(&throw_ode_error);
    dSetDebugHandler(&throw_ode_error);
  });
}

void set_pose(dBodyID body, const Pose& pose) {
  dBodySetPosition(body, pose.position.x(), pose.position.y(), pose.position.z());
  const Eigen::Quaterniond q = pose.orientation.normalized();
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body, dq);
}

// A geom without a body (an obstacle, a probe).
void set_geom_pose(dGeomID geom, const Pose& pose) {
  dGeomSetPosition(geom, pose.position.x(), pose.position.y(), pose.position.z());
  const Eigen::Quaterniond q = pose.orientation.normalized();
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dGeomSetQuaternion(geom, dq);
}

}  // namespace

PhysicsDivergence::PhysicsDivergence(const std::string& body, Time at, const std::string& what)
    : NumericDivergence("physics diverged: body '" + body + "' at t = " + format_time(at) + ": " + what),
      body_(body),
      at_(at) {}

World::World(const WorldParams& params) : params_(params) {
  if (params.dt <= 0) throw std::invalid_argument("physics dt must be > 0");
  init_ode();
  world_ = dWorldCreate();
  // Static geoms and body geoms in separate spaces: static pairs are never tested, and each body
  // is tested against the static set by AABB alone, without rebuilding a hash over the walls.
  static_space_ = dSimpleSpaceCreate(nullptr);
  body_space_ = dHashSpaceCreate(nullptr);
  contacts_ = dJointGroupCreate(0);
  dWorldSetGravity(world_, params.gravity.x(), params.gravity.y(), params.gravity.z());
  dWorldSetQuickStepNumIterations(world_, params.solver_iterations);
  dWorldSetERP(world_, params.erp);
  dWorldSetCFM(world_, params.cfm);
  dWorldSetContactSurfaceLayer(world_, 1e-4);
  ode_random_state_ = ode_random_seed(params.seed);
  if (params.ground) {
    dGeomID plane = dCreatePlane(static_space_, 0, 0, 1, 0);
    register_geom(plane, params.ground_surface);
    static_geoms_.push_back(plane);
  }
}

unsigned long ode_random_seed(std::uint64_t seed) {
  return static_cast<unsigned long>(RandomStream(seed, "ode").next_u64() & 0xFFFFFFFFull);
}

World::~World() {
  if (contacts_) dJointGroupDestroy(contacts_);
  if (body_space_) dSpaceDestroy(body_space_);  // destroys the geoms it contains
  if (static_space_) dSpaceDestroy(static_space_);
  if (world_) dWorldDestroy(world_);  // destroys bodies and joints
}

dGeomID World::make_geom(const Shape& shape, dSpaceID space) {
  switch (shape.kind) {
    case ShapeKind::box: return dCreateBox(space, shape.size.x(), shape.size.y(), shape.size.z());
    case ShapeKind::sphere: return dCreateSphere(space, shape.radius);
    case ShapeKind::cylinder: return dCreateCylinder(space, shape.radius, shape.length);
    case ShapeKind::capsule: return dCreateCapsule(space, shape.radius, shape.length);
  }
  throw std::invalid_argument("unknown shape kind");
}

void World::register_geom(dGeomID geom, const Surface& surface, std::optional<BodyIndex> body,
                          std::optional<std::size_t> obstacle) {
  auto info = std::make_unique<GeomInfo>(GeomInfo{static_cast<std::uint32_t>(geom_info_.size()), surface, body, obstacle});
  dGeomSetData(geom, info.get());
  geom_info_.push_back(std::move(info));
}

BodyIndex World::add_body(const BodySpec& spec) {
  if (!(spec.mass_kg > 0.0)) throw std::invalid_argument("body '" + spec.name + "': mass must be > 0");
  dBodyID body = dBodyCreate(world_);
  dMass mass;
  const Shape& s = spec.shape;
  switch (s.kind) {
    case ShapeKind::box: dMassSetBoxTotal(&mass, spec.mass_kg, s.size.x(), s.size.y(), s.size.z()); break;
    case ShapeKind::sphere: dMassSetSphereTotal(&mass, spec.mass_kg, s.radius); break;
    case ShapeKind::cylinder: dMassSetCylinderTotal(&mass, spec.mass_kg, 3, s.radius, s.length); break;
    case ShapeKind::capsule: dMassSetCapsuleTotal(&mass, spec.mass_kg, 3, s.radius, s.length); break;
  }
  dBodySetMass(body, &mass);
  set_pose(body, spec.pose);
  dBodySetLinearVel(body, spec.linear_velocity.x(), spec.linear_velocity.y(), spec.linear_velocity.z());
  dBodySetAngularVel(body, spec.angular_velocity.x(), spec.angular_velocity.y(), spec.angular_velocity.z());
  dGeomID geom = make_geom(s, body_space_);
  dGeomSetBody(geom, body);
  register_geom(geom, spec.surface, bodies_.size());
  bodies_.push_back(Body{spec.name, body, geom});
  return bodies_.size() - 1;
}

void World::add_obstacle(const ObstacleSpec& spec) {
  dGeomID geom = make_geom(spec.shape, static_space_);
  set_geom_pose(geom, spec.pose);
  register_geom(geom, spec.surface, std::nullopt, obstacles_++);
  static_geoms_.push_back(geom);
}

std::optional<double> World::ray_distance(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                         double max_length_m) const {
  dGeomID ray = dCreateRay(nullptr, max_length_m);
  dGeomRaySet(ray, origin.x(), origin.y(), origin.z(), direction.x(), direction.y(), direction.z());
  std::optional<double> nearest;
  const int n = dSpaceGetNumGeoms(static_space_);
  for (int i = 0; i < n; ++i) {
    dContactGeom contact;
    if (dCollide(ray, dSpaceGetGeom(static_space_, i), 1, &contact, sizeof(dContactGeom)) > 0 &&
        (!nearest || contact.depth < *nearest))
      nearest = contact.depth;  // a ray's contact depth is its distance from the ray's start
  }
  dGeomDestroy(ray);
  return nearest;
}

namespace {
struct CandidatePairs {
  std::vector<std::pair<dGeomID, dGeomID>> pairs;
};

void collect_pair(void* data, dGeomID a, dGeomID b) {
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (!ba && !bb) return;  // static against static
  if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
  auto* out = static_cast<CandidatePairs*>(data);
  out->pairs.emplace_back(a, b);
}
}  // namespace

void World::collide() {
  CandidatePairs candidates;
  dSpaceCollide(body_space_, &candidates, &collect_pair);
  dSpaceCollide2(reinterpret_cast<dGeomID>(body_space_), reinterpret_cast<dGeomID>(static_space_), &candidates, &collect_pair);
  // Order the pairs by stable ids so contact joints are created in the same order every run.
  auto id_of = [](dGeomID g) { return static_cast<const GeomInfo*>(dGeomGetData(g))->id; };
  for (auto& p : candidates.pairs)
    if (id_of(p.first) > id_of(p.second)) std::swap(p.first, p.second);
  std::sort(candidates.pairs.begin(), candidates.pairs.end(), [&](const auto& x, const auto& y) {
    const auto kx = std::make_pair(id_of(x.first), id_of(x.second));
    const auto ky = std::make_pair(id_of(y.first), id_of(y.second));
    return kx < ky;
  });
  std::vector<dContact> contact(static_cast<std::size_t>(params_.max_contacts_per_pair));
  obstacle_contacts_.clear();
  for (const auto& [a, b] : candidates.pairs) {
    const int n = dCollide(a, b, params_.max_contacts_per_pair, &contact[0].geom, sizeof(dContact));
    if (n <= 0) continue;
    const auto* sa = static_cast<const GeomInfo*>(dGeomGetData(a));
    const auto* sb = static_cast<const GeomInfo*>(dGeomGetData(b));
    if (sa->body && sb->obstacle) obstacle_contacts_.push_back({*sa->body, *sb->obstacle, n});
    if (sb->body && sa->obstacle) obstacle_contacts_.push_back({*sb->body, *sa->obstacle, n});
    const double mu = std::sqrt(sa->surface.friction * sb->surface.friction);
    const double bounce = std::max(sa->surface.restitution, sb->surface.restitution);
    for (int i = 0; i < n; ++i) {
      dContact& c = contact[static_cast<std::size_t>(i)];
      // Approx1: the friction limit is mu times the normal force, so sliding decelerates at mu*g.
      c.surface.mode = dContactApprox1 | (bounce > 0.0 ? dContactBounce : 0);
      c.surface.mu = mu;
      c.surface.bounce = bounce;
      c.surface.bounce_vel = 0.01;
      dJointID j = dJointCreateContact(world_, contacts_, &c);
      dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
    }
  }
}

double World::obstacle_penetration_m(const Shape& shape, const Pose& pose) const {
  dGeomID probe = make_geom(shape, nullptr);  // in no space: it collides only where asked
  set_geom_pose(probe, pose);
  std::vector<dContactGeom> contact(static_cast<std::size_t>(params_.max_contacts_per_pair));
  double deepest = 0.0;
  for (dGeomID obstacle : static_geoms_) {
    if (!static_cast<const GeomInfo*>(dGeomGetData(obstacle))->obstacle) continue;  // the ground
    const int n = dCollide(probe, obstacle, params_.max_contacts_per_pair, contact.data(), sizeof(dContactGeom));
    for (int i = 0; i < n; ++i) deepest = std::max(deepest, contact[static_cast<std::size_t>(i)].depth);
  }
  dGeomDestroy(probe);
  return deepest;
}

void World::step() {
  collide();
  {
    std::lock_guard<std::mutex> lock(ode_random_mutex);
    dRandSetSeed(ode_random_state_);
    try {
      dWorldQuickStep(world_, to_seconds(params_.dt));
    } catch (const OdeInternalError& e) {
      dJointGroupEmpty(contacts_);
      throw PhysicsDivergence(first_non_finite_body().value_or("(unknown)"), time_ + params_.dt, e.what());
    }
    ode_random_state_ = dRandGetSeed();
  }
  dJointGroupEmpty(contacts_);
  time_ += params_.dt;
  check_divergence();
}

std::optional<std::string> World::first_non_finite_body() const {
  for (const Body& b : bodies_) {
    const dReal* values[] = {dBodyGetPosition(b.body), dBodyGetLinearVel(b.body), dBodyGetAngularVel(b.body)};
    for (const dReal* v : values)
      for (int i = 0; i < 3; ++i)
        if (!std::isfinite(v[i])) return b.name;
    const dReal* q = dBodyGetQuaternion(b.body);
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(q[i])) return b.name;
  }
  return std::nullopt;
}

void World::check_divergence() const {
  for (const Body& b : bodies_) {
    const dReal* p = dBodyGetPosition(b.body);
    const dReal* v = dBodyGetLinearVel(b.body);
    const dReal* w = dBodyGetAngularVel(b.body);
    const dReal* q = dBodyGetQuaternion(b.body);
    // The orientation first: a NaN quaternion leaves the position finite for a step or more.
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(q[i])) throw PhysicsDivergence(b.name, time_, "orientation is not finite");
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i]))
        throw PhysicsDivergence(b.name, time_, "state is not finite");
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (speed > params_.max_speed_m_s) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "speed %.6g m/s exceeds the bound %.6g m/s", speed, params_.max_speed_m_s);
      throw PhysicsDivergence(b.name, time_, buf);
    }
  }
}

BodyState World::body_state(BodyIndex i) const {
  const Body& b = bodies_.at(i);
  const dReal* p = dBodyGetPosition(b.body);
  const dReal* q = dBodyGetQuaternion(b.body);
  const dReal* v = dBodyGetLinearVel(b.body);
  const dReal* w = dBodyGetAngularVel(b.body);
  BodyState s;
  s.pose.position = Eigen::Vector3d(p[0], p[1], p[2]);
  s.pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  s.linear_velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  s.angular_velocity = Eigen::Vector3d(w[0], w[1], w[2]);
  return s;
}

void World::add_force(BodyIndex i, const Eigen::Vector3d& f) { dBodyAddForce(bodies_.at(i).body, f.x(), f.y(), f.z()); }

void World::add_torque(BodyIndex i, const Eigen::Vector3d& t) {
  dBodyAddTorque(bodies_.at(i).body, t.x(), t.y(), t.z());
}

void World::hash_state(StateHash& hash) const {
  for (const Body& b : bodies_) {
    const dReal* p = dBodyGetPosition(b.body);
    const dReal* q = dBodyGetQuaternion(b.body);
    const dReal* v = dBodyGetLinearVel(b.body);
    const dReal* w = dBodyGetAngularVel(b.body);
    for (int k = 0; k < 3; ++k) hash.add_double(p[k]);
    for (int k = 0; k < 4; ++k) hash.add_double(q[k]);
    for (int k = 0; k < 3; ++k) hash.add_double(v[k]);
    for (int k = 0; k < 3; ++k) hash.add_double(w[k]);
  }
}

}  // namespace mite::sim
