#include "robots/rig.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <ode/ode.h>

namespace mite::robots {

sim::Problems RigParams::validate() const {
  sim::Problems problems;
  if (name.empty()) problems.push_back("name: expected a non-empty string");
  if (start) {
    if (!path.waypoints.empty()) problems.push_back("path: a commanded rig (start set) has no path");
    if (!start->position.allFinite()) problems.push_back("start: expected a finite position");
  } else {
    sim::append_nested(problems, "path", path.validate());
  }
  for (int k = 0; k < 3; ++k) sim::require_in(problems, "body_size_m/" + std::to_string(k), body_size_m[k], 1e-4, 10.0);
  sim::require_in(problems, "mass_kg", mass_kg, 1e-6, 1000.0);
  return problems;
}

Rig::Rig(sim::World& world, const RigParams& params) : world_(world), params_(params) {
  sim::throw_if_any(params.validate(), "rig '" + params.name + "'");
  sim::BodySpec spec;
  spec.name = params.name;
  spec.shape.kind = sim::ShapeKind::box;
  spec.shape.size = params.body_size_m;
  spec.mass_kg = params.mass_kg;
  if (params.start) {
    const double yaw = yaw_of(params.start->orientation.normalized());
    spec.pose = sim::Pose{params.start->position, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))};
  } else {
    const PathSample start = path_at(params.path, world.time());
    spec.pose = sim::Pose{start.position_m, start.orientation};
  }
  body_ = world.add_body(spec);
  dBodySetKinematic(world.ode_body(body_));
}

void Rig::apply_controls(sim::Time now) {
  dBodyID body = world_.ode_body(body_);
  if (disabled_) {
    dBodySetLinearVel(body, 0.0, 0.0, 0.0);
    dBodySetAngularVel(body, 0.0, 0.0, 0.0);
    return;
  }
  if (commanded()) {
    dBodySetLinearVel(body, twist_.linear_m_s.x(), twist_.linear_m_s.y(), twist_.linear_m_s.z());
    dBodySetAngularVel(body, 0.0, 0.0, twist_.yaw_rate_rad_s);
    return;
  }
  const PathSample s = path_at(params_.path, now);
  dBodySetPosition(body, s.position_m.x(), s.position_m.y(), s.position_m.z());
  const dQuaternion q = {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()};
  dBodySetQuaternion(body, q);
  dBodySetLinearVel(body, s.velocity_m_s.x(), s.velocity_m_s.y(), s.velocity_m_s.z());
  dBodySetAngularVel(body, s.angular_velocity_rad_s.x(), s.angular_velocity_rad_s.y(), s.angular_velocity_rad_s.z());
}

void Rig::set_twist(const KinematicTwist& twist) {
  if (!commanded()) throw std::logic_error("rig '" + params_.name + "': a scripted rig follows its path, not a twist");
  if (!twist.linear_m_s.allFinite() || !std::isfinite(twist.yaw_rate_rad_s))
    throw sim::NumericDivergence("rig '" + params_.name + "': twist is not finite");
  twist_ = twist;
}

void Rig::disable() {
  disabled_ = true;
  apply_controls(world_.time());
}

}  // namespace mite::robots
