#include "robots/quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <ode/ode.h>

namespace mite::robots {

sim::Problems QuadrotorParams::validate() const {
  sim::Problems problems;
  if (name.empty()) problems.push_back("name: expected a non-empty string");
  sim::append_nested(problems, "airframe", airframe.validate());
  sim::append_nested(problems, "controller", controller.validate());
  for (int i = 0; i < 3; ++i) {
    sim::require_finite(problems, "start_position_m/" + std::to_string(i), start_position_m[i]);
    sim::require_finite(problems, "start_velocity_m_s/" + std::to_string(i), start_velocity_m_s[i]);
    sim::require_finite(problems, "start_body_rates_rad_s/" + std::to_string(i), start_body_rates_rad_s[i]);
  }
  sim::require_finite(problems, "start_yaw_rad", start_yaw_rad);
  sim::require_in(problems, "surface_friction", surface_friction, 0.0, 10.0);
  return problems;
}

Quadrotor::Quadrotor(sim::World& world, const QuadrotorParams& params)
    : world_(world), params_(params), command_(PositionCommand{params.start_position_m, params.start_yaw_rad}) {
  sim::throw_if_any(params.validate(), "quadrotor '" + params.name + "'");
  const QuadrotorAirframe& a = params.airframe;
  const Eigen::Quaterniond orientation(Eigen::AngleAxisd(params.start_yaw_rad, Eigen::Vector3d::UnitZ()));
  sim::BodySpec spec;
  spec.name = params.name;
  spec.shape.kind = sim::ShapeKind::box;
  spec.shape.size = a.frame_size_m;
  spec.mass_kg = a.mass_kg;
  spec.pose = sim::Pose{params.start_position_m, orientation};
  spec.linear_velocity = params.start_velocity_m_s;
  spec.angular_velocity = orientation * params.start_body_rates_rad_s;
  spec.surface = sim::Surface{params.surface_friction, 0.0};
  body_ = world.add_body(spec);
  // The box's uniform-density inertia is not the Crazyflie's: set the identified one.
  dMass mass;
  dMassSetParameters(&mass, a.mass_kg, 0.0, 0.0, 0.0, a.inertia_kg_m2.x(), a.inertia_kg_m2.y(), a.inertia_kg_m2.z(),
                     0.0, 0.0, 0.0);
  dBodySetMass(world.ode_body(body_), &mass);
  // In flight at the start: every rotor already gives its share of the weight.
  const double hover = a.mass_kg * -world.params().gravity.z() / kRotors;
  thrusts_.fill(std::clamp(hover, 0.0, a.max_thrust_per_rotor_n));
  commanded_ = thrusts_;
}

void Quadrotor::command(const FlightCommand& command) {
  const std::string who = "quadrotor '" + params_.name + "': ";
  if (const auto* m = std::get_if<MotorCommand>(&command)) {
    // A non-finite command is a controller that diverged (a numeric failure of the run); a
    // negative thrust is a caller's mistake.
    for (double t : m->thrusts_n) {
      if (!std::isfinite(t)) throw sim::NumericDivergence(who + "motor thrusts are not finite");
      if (t < 0.0) throw std::invalid_argument(who + "motor thrusts must be >= 0");
    }
  } else if (const auto* r = std::get_if<RateCommand>(&command)) {
    if (!r->body_rates_rad_s.allFinite() || !std::isfinite(r->thrust_n))
      throw sim::NumericDivergence(who + "rate command is not finite");
  } else if (const auto* at = std::get_if<AttitudeCommand>(&command)) {
    if (!std::isfinite(at->roll_rad + at->pitch_rad + at->yaw_rad + at->thrust_n))
      throw sim::NumericDivergence(who + "attitude command is not finite");
  } else if (const auto* p = std::get_if<PositionCommand>(&command)) {
    if (!p->position_m.allFinite() || !std::isfinite(p->yaw_rad) || !p->velocity_m_s.allFinite())
      throw sim::NumericDivergence(who + "position command is not finite");
  } else if (const auto* path = std::get_if<PathCommand>(&command)) {
    sim::throw_if_any(path->path.validate(), who + "path command");
  }
  command_ = command;
}

void Quadrotor::set_position_feedback(const std::optional<PositionFeedback>& feedback) {
  if (feedback && !(feedback->position_m.allFinite() && feedback->velocity_m_s.allFinite()))
    throw sim::NumericDivergence("quadrotor '" + params_.name + "': position feedback is not finite");
  position_feedback_ = feedback;
}

FlightState Quadrotor::flight_state() const {
  const sim::BodyState s = world_.body_state(body_);
  FlightState f;
  f.position = s.pose.position;
  f.velocity = s.linear_velocity;
  f.orientation = s.pose.orientation.normalized();
  f.body_rates = f.orientation.conjugate() * s.angular_velocity;
  return f;
}

void Quadrotor::apply_controls(sim::Time now) {
  if (disabled_) return;
  const QuadrotorAirframe& a = params_.airframe;
  const double dt_s = sim::to_seconds(world_.params().dt);
  const FlightState state = flight_state();
  const FlightControllerParams& c = params_.controller;

  if (const auto* m = std::get_if<MotorCommand>(&command_)) {
    for (int i = 0; i < kRotors; ++i) commanded_[i] = std::min(m->thrusts_n[i], a.max_thrust_per_rotor_n);
  } else {
    Eigen::Vector3d rates;
    double thrust = 0.0;
    if (const auto* r = std::get_if<RateCommand>(&command_)) {
      rates = r->body_rates_rad_s;
      thrust = r->thrust_n;
    } else if (const auto* at = std::get_if<AttitudeCommand>(&command_)) {
      const Eigen::Quaterniond target = Eigen::AngleAxisd(at->yaw_rad, Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(at->pitch_rad, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(at->roll_rad, Eigen::Vector3d::UnitX());
      rates = attitude_to_rates(c, memory_, state, target, dt_s);
      thrust = at->thrust_n;
    } else {
      Eigen::Vector3d target = Eigen::Vector3d::Zero(), target_velocity = Eigen::Vector3d::Zero(),
                      target_acceleration = Eigen::Vector3d::Zero();
      double yaw = 0.0;
      if (const auto* p = std::get_if<PositionCommand>(&command_)) {
        target = p->position_m;
        target_velocity = p->velocity_m_s;
        yaw = p->yaw_rad;
      } else {
        const PathSample s = path_at(std::get<PathCommand>(command_).path, now);
        target = s.position_m;
        target_velocity = s.velocity_m_s;
        target_acceleration = s.acceleration_m_s2;
        const Eigen::Vector3d forward = s.orientation * Eigen::Vector3d::UnitX();
        yaw = std::atan2(forward.y(), forward.x());
      }
      FlightState position_state = state;
      if (position_feedback_) {
        position_state.position = position_feedback_->position_m;
        position_state.velocity = position_feedback_->velocity_m_s;
      }
      const ThrustAndAttitude ta = position_hold(c, memory_, position_state, target, yaw, a.mass_kg, -world_.params().gravity.z(), dt_s,
                                                 target_velocity, target_acceleration);
      rates = attitude_to_rates(c, memory_, state, ta.attitude, dt_s);
      thrust = ta.thrust_n;
    }
    const Eigen::Vector3d torque = rates_to_torques(c, memory_, state, rates, a.inertia_kg_m2, dt_s);
    commanded_ = mix(a, Wrench{thrust, torque});
  }

  for (int i = 0; i < kRotors; ++i)
    thrusts_[i] = lagged_thrust(thrusts_[i], commanded_[i], dt_s, a.motor_time_constant_s);
  const Wrench wrench = wrench_from_thrusts(a, thrusts_);
  world_.add_force(body_, state.orientation * Eigen::Vector3d(0.0, 0.0, wrench.thrust_n));
  world_.add_torque(body_, state.orientation * wrench.torque_nm);
}

void Quadrotor::after_step() {
  if (disabled_) return;
  const double dt_s = sim::to_seconds(world_.params().dt);
  for (int i = 0; i < kRotors; ++i) work_j_[i] += induced_power_w(params_.airframe, thrusts_[i]) * dt_s;
}

void Quadrotor::disable() {
  disabled_ = true;
  thrusts_.fill(0.0);
  commanded_.fill(0.0);
}

QuadrotorState Quadrotor::state() const {
  QuadrotorState s;
  s.body = world_.body_state(body_);
  s.thrusts_n = thrusts_;
  s.commanded_thrusts_n = commanded_;
  for (int i = 0; i < kRotors; ++i) s.rotor_speeds_rad_s[i] = rotor_speed_rad_s(params_.airframe, thrusts_[i]);
  return s;
}

std::vector<ActuatorWork> Quadrotor::actuator_work() const {
  std::vector<ActuatorWork> work;
  for (int i = 0; i < kRotors; ++i) work.push_back({"rotor" + std::to_string(i), work_j_[static_cast<std::size_t>(i)]});
  return work;
}

double Quadrotor::total_work_j() const {
  double total = 0.0;
  for (double w : work_j_) total += w;
  return total;
}

}  // namespace mite::robots
