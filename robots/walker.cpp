#include "robots/walker.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>
#include <ode/ode.h>

namespace mite::robots {

struct Walker::Feedback {
  dJointFeedback ode{};
};

namespace {

constexpr double kPi = std::numbers::pi;
// Hips sit along 80 % of the chassis length, so the front and rear feet stay under it.
constexpr double kHipSpanFraction = 0.8;

Eigen::Vector3d to_eigen(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// +1 for a left leg (even index), -1 for a right one.
double side_of(int leg) { return leg % 2 == 0 ? 1.0 : -1.0; }

Eigen::Vector3d hip_in_chassis(const WalkerParams& p, int leg) {
  const int pairs = p.legs / 2;
  const int pair = leg / 2;
  const double half_span = 0.5 * kHipSpanFraction * p.body_length_m;
  const double x = half_span * (1.0 - 2.0 * pair / (pairs - 1));
  return {x, side_of(leg) * (0.5 * p.body_width_m + p.hip_radius_m), 0.0};
}

void check_gait(sim::Problems& problems, const std::vector<LegGait>& gait, int legs) {
  if (static_cast<int>(gait.size()) != legs) {
    problems.push_back("gait: expected " + std::to_string(legs) + " entries (one per leg), got " +
                       std::to_string(gait.size()));
    return;
  }
  for (std::size_t i = 0; i < gait.size(); ++i) {
    sim::append_nested(problems, "gait/" + std::to_string(i) + "/swing", gait[i].swing.validate());
    sim::append_nested(problems, "gait/" + std::to_string(i) + "/lift", gait[i].lift.validate());
  }
}

}  // namespace

std::vector<LegGait> trot_gait(int legs, double frequency_hz, double swing_amplitude_rad, double lift_amplitude_rad) {
  std::vector<LegGait> gait;
  for (int leg = 0; leg < legs; ++leg) {
    const int pair = leg / 2;
    const int side = leg % 2;
    const double phase = ((pair + side) % 2 == 0) ? 0.0 : kPi;
    LegGait g;
    g.swing = Oscillator{frequency_hz, swing_amplitude_rad, phase, 0.0};
    g.lift = Oscillator{frequency_hz, lift_amplitude_rad, phase + 0.5 * kPi, lift_amplitude_rad};
    gait.push_back(g);
  }
  return gait;
}

sim::Problems WalkerParams::validate() const {
  sim::Problems problems;
  if (name.empty()) problems.push_back("name: expected a non-empty string");
  if (legs < 4 || legs > 8 || legs % 2 != 0)
    problems.push_back("legs: expected an even integer in [4, 8], got " + std::to_string(legs));
  sim::require_in(problems, "body_length_m", body_length_m, 1e-4, 1.0);
  sim::require_in(problems, "body_width_m", body_width_m, 1e-4, 1.0);
  sim::require_in(problems, "body_height_m", body_height_m, 1e-4, 1.0);
  sim::require_in(problems, "body_mass_kg", body_mass_kg, 1e-7, 10.0);
  sim::require_in(problems, "hip_radius_m", hip_radius_m, 1e-5, 0.1);
  sim::require_in(problems, "hip_mass_kg", hip_mass_kg, 1e-8, 1.0);
  sim::require_in(problems, "leg_length_m", leg_length_m, 1e-4, 1.0);
  sim::require_in(problems, "leg_radius_m", leg_radius_m, 1e-5, 0.1);
  sim::require_in(problems, "leg_mass_kg", leg_mass_kg, 1e-8, 1.0);
  if (leg_radius_m >= hip_radius_m)
    problems.push_back("leg_radius_m: expected less than hip_radius_m (" + sim::format_number(hip_radius_m) +
                       ") so a vertical leg clears the chassis, got " + sim::format_number(leg_radius_m));
  if (leg_length_m <= 2.0 * leg_radius_m)
    problems.push_back("leg_length_m: expected more than twice leg_radius_m (" + sim::format_number(2.0 * leg_radius_m) +
                       "), got " + sim::format_number(leg_length_m));
  sim::require_in(problems, "foot_friction", foot_friction, 0.0, 10.0);
  sim::require_above(problems, "motor_gain_per_s", motor_gain_per_s, 0.0);
  sim::require_above(problems, "motor_max_torque_nm", motor_max_torque_nm, 0.0);
  sim::require_finite(problems, "start_xy_m/0", start_xy_m.x());
  sim::require_finite(problems, "start_xy_m/1", start_xy_m.y());
  sim::require_finite(problems, "start_yaw_rad", start_yaw_rad);
  sim::require_in(problems, "drop_height_m", drop_height_m, 0.0, 0.1);
  if (legs >= 4 && legs <= 8 && legs % 2 == 0) check_gait(problems, gait, legs);
  return problems;
}

double standing_height_m(const WalkerParams& params) { return params.leg_length_m; }

Walker::Walker(sim::World& world, const WalkerParams& params) : world_(world), params_(params) {
  sim::throw_if_any(params.validate(), "walker '" + params.name + "'");
  const double dt_s = sim::to_seconds(world.params().dt);
  if (params.motor_gain_per_s * dt_s > 1.0)
    throw std::invalid_argument("walker '" + params.name + "': motor_gain_per_s x physics dt = " +
                                sim::format_number(params.motor_gain_per_s * dt_s) +
                                " exceeds 1: the position loop would overshoot every step");

  if (world.params().solver_iterations < kWalkerMinSolverIterations)
    throw std::invalid_argument("walker '" + params.name + "': the world's solver_iterations is " +
                                std::to_string(world.params().solver_iterations) + "; a walker needs at least " +
                                std::to_string(kWalkerMinSolverIterations) +
                                " for its joints to hold and its work to be measured right");

  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(params.start_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Quaterniond orientation(yaw);
  const Eigen::Vector3d centre(params.start_xy_m.x(), params.start_xy_m.y(),
                               standing_height_m(params) + params.drop_height_m);
  const sim::Surface foot{params.foot_friction, 0.0};

  sim::BodySpec chassis;
  chassis.name = params.name + "/chassis";
  chassis.shape.kind = sim::ShapeKind::box;
  chassis.shape.size = Eigen::Vector3d(params.body_length_m, params.body_width_m, params.body_height_m);
  chassis.mass_kg = params.body_mass_kg;
  chassis.pose = sim::Pose{centre, orientation};
  chassis.surface = foot;
  chassis_ = world.add_body(chassis);
  bodies_.push_back(chassis_);

  for (int leg = 0; leg < params.legs; ++leg) {
    const std::string prefix = params.name + "/leg" + std::to_string(leg);
    const Eigen::Vector3d hip = centre + yaw * hip_in_chassis(params, leg);

    sim::BodySpec hip_spec;
    hip_spec.name = prefix + "/hip";
    hip_spec.shape.kind = sim::ShapeKind::sphere;
    hip_spec.shape.radius = params.hip_radius_m;
    hip_spec.mass_kg = params.hip_mass_kg;
    hip_spec.pose = sim::Pose{hip, orientation};
    hip_spec.surface = foot;
    const sim::BodyIndex hip_body = world.add_body(hip_spec);

    sim::BodySpec leg_spec;
    leg_spec.name = prefix + "/leg";
    leg_spec.shape.kind = sim::ShapeKind::capsule;  // along its local z: vertical at rest
    leg_spec.shape.radius = params.leg_radius_m;
    leg_spec.shape.length = params.leg_length_m - 2.0 * params.leg_radius_m;
    leg_spec.mass_kg = params.leg_mass_kg;
    leg_spec.pose = sim::Pose{hip - Eigen::Vector3d(0, 0, 0.5 * params.leg_length_m), orientation};
    leg_spec.surface = foot;
    const sim::BodyIndex leg_body = world.add_body(leg_spec);
    bodies_.push_back(hip_body);
    bodies_.push_back(leg_body);

    // ODE's hinge angle grows when body 1 turns positively about the axis relative to body 2,
    // so each axis is the opposite of the direction our convention turns the child in.
    const Eigen::Vector3d swing_axis = yaw * Eigen::Vector3d(0.0, 1.0, 0.0);                // foot forward
    const Eigen::Vector3d lift_axis = yaw * Eigen::Vector3d(-side_of(leg), 0.0, 0.0);      // foot outwards
    const std::pair<sim::BodyIndex, sim::BodyIndex> links[2] = {{chassis_, hip_body}, {hip_body, leg_body}};
    const Eigen::Vector3d axes[2] = {swing_axis, lift_axis};
    for (int k = 0; k < 2; ++k) {
      Joint joint;
      joint.hinge = dJointCreateHinge(world.ode_world(), nullptr);
      dJointAttach(joint.hinge, world.ode_body(links[k].first), world.ode_body(links[k].second));
      dJointSetHingeAnchor(joint.hinge, hip.x(), hip.y(), hip.z());
      dJointSetHingeAxis(joint.hinge, axes[k].x(), axes[k].y(), axes[k].z());
      dJointSetHingeParam(joint.hinge, dParamFMax, params.motor_max_torque_nm);
      dJointSetHingeParam(joint.hinge, dParamVel, 0.0);
      joint.feedback = std::make_unique<Feedback>();
      dJointSetFeedback(joint.hinge, &joint.feedback->ode);
      joints_.push_back(std::move(joint));
    }
  }
}

Walker::~Walker() {
  // The world owns the joints, but they point at our feedback buffers: detach them.
  for (Joint& joint : joints_) dJointSetFeedback(joint.hinge, nullptr);
}

void Walker::set_gait(const std::vector<LegGait>& gait) {
  sim::Problems problems;
  check_gait(problems, gait, params_.legs);
  sim::throw_if_any(problems, "walker '" + params_.name + "'");
  params_.gait = gait;
}

void Walker::set_joint_targets(const std::vector<Eigen::Vector2d>& swing_lift_rad) {
  if (static_cast<int>(swing_lift_rad.size()) != params_.legs)
    throw std::invalid_argument("walker '" + params_.name + "': expected " + std::to_string(params_.legs) +
                                " joint target pairs, got " + std::to_string(swing_lift_rad.size()));
  for (const Eigen::Vector2d& t : swing_lift_rad)
    if (!t.allFinite()) throw sim::NumericDivergence("walker '" + params_.name + "': joint target is not finite");
  direct_targets_ = swing_lift_rad;
}

void Walker::clear_joint_targets() { direct_targets_.reset(); }

void Walker::command(Joint& joint, double target_rad) {
  const double error = target_rad - dJointGetHingeAngle(joint.hinge);
  dJointSetHingeParam(joint.hinge, dParamVel, params_.motor_gain_per_s * error);
}

void Walker::apply_controls(sim::Time now) {
  if (disabled_) return;
  const double t = sim::to_seconds(now);
  for (int leg = 0; leg < params_.legs; ++leg) {
    const std::size_t i = static_cast<std::size_t>(leg);
    double swing, lift;
    if (direct_targets_) {
      swing = (*direct_targets_)[i].x();
      lift = (*direct_targets_)[i].y();
    } else {
      swing = oscillator_angle(params_.gait[i].swing, t);
      lift = oscillator_angle(params_.gait[i].lift, t);
    }
    command(joints_[2 * i], swing);
    command(joints_[2 * i + 1], lift);
  }
}

double Walker::motor_torque(const Joint& joint) const {
  // ODE's feedback torque on body 1 is about its centre of mass and includes the moment of the
  // anchor force; removing that moment leaves the hinge's own torques, of which only the
  // motor's lies along the axis (the hinge's rigid-axis torques are perpendicular to it).
  const dJointFeedback& fb = joint.feedback->ode;
  dVector3 anchor, axis;
  dJointGetHingeAnchor(joint.hinge, anchor);
  dJointGetHingeAxis(joint.hinge, axis);
  const Eigen::Vector3d lever = to_eigen(anchor) - to_eigen(dBodyGetPosition(dJointGetBody(joint.hinge, 0)));
  const Eigen::Vector3d own_torque = to_eigen(fb.t1) - lever.cross(to_eigen(fb.f1));
  return own_torque.dot(to_eigen(axis));
}

void Walker::after_step() {
  const double dt_s = sim::to_seconds(world_.params().dt);
  for (Joint& joint : joints_) {
    joint.torque_nm = disabled_ ? 0.0 : motor_torque(joint);
    // Negative work (the motor braking the leg) is counted as spent too: piezo and
    // electromagnetic microactuators do not recover it.
    joint.work_j += std::abs(joint.torque_nm * dJointGetHingeAngleRate(joint.hinge)) * dt_s;
  }
}

void Walker::disable() {
  disabled_ = true;
  for (Joint& joint : joints_) {
    dJointSetHingeParam(joint.hinge, dParamVel, 0.0);
    dJointSetHingeParam(joint.hinge, dParamFMax, 0.0);
  }
}

sim::BodyState Walker::chassis_state() const { return world_.body_state(chassis_); }

std::vector<LegReading> Walker::legs() const {
  std::vector<LegReading> readings(static_cast<std::size_t>(params_.legs));
  auto read = [](const Joint& j) {
    return JointReading{dJointGetHingeAngle(j.hinge), dJointGetHingeAngleRate(j.hinge), j.torque_nm};
  };
  for (std::size_t i = 0; i < readings.size(); ++i) {
    readings[i].swing = read(joints_[2 * i]);
    readings[i].lift = read(joints_[2 * i + 1]);
  }
  return readings;
}

std::vector<ActuatorWork> Walker::actuator_work() const {
  std::vector<ActuatorWork> work;
  for (std::size_t j = 0; j < joints_.size(); ++j)
    work.push_back({"leg" + std::to_string(j / 2) + (j % 2 == 0 ? "/swing" : "/lift"), joints_[j].work_j});
  return work;
}

double Walker::total_work_j() const {
  double total = 0.0;
  for (const Joint& joint : joints_) total += joint.work_j;
  return total;
}

}  // namespace mite::robots
