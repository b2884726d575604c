#include "robots/rig.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <ode/ode.h>

namespace mite::robots {
namespace {

// How far a commanded rig may sink into an obstacle: deep enough for ODE to report the contact
// (a bump), a thousandth of a 3 cm body; assumption.
constexpr double kContactSkinM = 3e-5;
// Bisections of a blocked step: its last 2^-12 (at 0.12 m/s and 1 ms, 30 nm) is lost.
constexpr int kStopBisections = 12;

}  // namespace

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
    const StepShares share = free_shares_of_step();
    const Eigen::Vector3d v = share.linear * twist_.linear_m_s;
    dBodySetLinearVel(body, v.x(), v.y(), v.z());
    dBodySetAngularVel(body, 0.0, 0.0, share.turn * twist_.yaw_rate_rad_s);
    return;
  }
  const PathSample s = path_at(params_.path, now);
  dBodySetPosition(body, s.position_m.x(), s.position_m.y(), s.position_m.z());
  const dQuaternion q = {s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()};
  dBodySetQuaternion(body, q);
  dBodySetLinearVel(body, s.velocity_m_s.x(), s.velocity_m_s.y(), s.velocity_m_s.z());
  dBodySetAngularVel(body, s.angular_velocity_rad_s.x(), s.angular_velocity_rad_s.y(), s.angular_velocity_rad_s.z());
}

// The rig's box where this step's twist would take it, checked against the obstacles: the
// translation first (at the present heading), then the turn (where the translation ends). Each
// is taken whole when the box sinks no deeper than kContactSkinM (or than it already is: pushed
// in, it may get out), else its largest share that does, by bisection. Apart, a turn that would
// dig a corner into the wall does not hold back a move away from it. Sinking the skin's depth in
// lets ODE see the touch, so a stop against a wall still counts as a bump.
Rig::StepShares Rig::free_shares_of_step() const {
  if (twist_.linear_m_s.isZero() && twist_.yaw_rate_rad_s == 0.0) return {1.0, 1.0};
  const double dt = sim::to_seconds(world_.params().dt);
  const sim::BodyState now = state();
  sim::Shape box;
  box.kind = sim::ShapeKind::box;
  box.size = params_.body_size_m;
  const auto depth_at = [&](double moved, double turned) {
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(turned * twist_.yaw_rate_rad_s * dt, Eigen::Vector3d::UnitZ()));
    return world_.obstacle_penetration_m(box, {now.pose.position + moved * dt * twist_.linear_m_s, turn * now.pose.orientation});
  };
  std::optional<double> allowed;
  const auto largest_share = [&](const auto& depth_after) {
    const double whole = depth_after(1.0);
    if (whole <= kContactSkinM) return 1.0;
    if (!allowed) allowed = std::max(kContactSkinM, depth_at(0.0, 0.0));
    if (whole <= *allowed) return 1.0;
    double free = 0.0, blocked = 1.0;
    for (int i = 0; i < kStopBisections; ++i) {
      const double mid = (free + blocked) / 2;
      (depth_after(mid) <= *allowed ? free : blocked) = mid;
    }
    return free;
  };
  StepShares shares;
  shares.linear = twist_.linear_m_s.isZero() ? 1.0 : largest_share([&](double s) { return depth_at(s, 0.0); });
  shares.turn = twist_.yaw_rate_rad_s == 0.0 ? 1.0 : largest_share([&](double s) { return depth_at(shares.linear, s); });
  return shares;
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
