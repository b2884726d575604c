#include "scenarios/config/read_robots.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace mite::scenarios {
namespace {

constexpr double kDeg = M_PI / 180.0;

robots::Oscillator read_oscillator(ObjectReader o, const robots::Oscillator& fallback) {
  robots::Oscillator osc;
  osc.frequency_hz = o.number("frequency_hz", fallback.frequency_hz, Range::any());
  osc.amplitude_rad = o.number("amplitude_rad", fallback.amplitude_rad, Range::any());
  osc.phase_rad = o.number("phase_rad", fallback.phase_rad, Range::any());
  osc.offset_rad = o.number("offset_rad", fallback.offset_rad, Range::any());
  o.finish();
  return osc;
}

robots::PidGains read_gains(ObjectReader o, const robots::PidGains& fallback) {
  robots::PidGains g;
  g.kp = o.number("kp", fallback.kp, Range::any());
  g.ki = o.number("ki", fallback.ki, Range::any());
  g.kd = o.number("kd", fallback.kd, Range::any());
  g.integral_limit = o.number("integral_limit", fallback.integral_limit, Range::any());
  o.finish();
  return g;
}

robots::AxisGains read_axis_gains(ObjectReader o, const robots::AxisGains& fallback) {
  robots::AxisGains a;
  a.x = read_gains(o.object("x"), fallback.x);
  a.y = read_gains(o.object("y"), fallback.y);
  a.z = read_gains(o.object("z"), fallback.z);
  o.finish();
  return a;
}

// `parent`/waypoints: timed waypoints {t_s, position_m, yaw_deg, pitch_deg, roll_deg}, at least one.
// `hint` ends the message of a missing path.
robots::WaypointPath read_waypoint_path(ObjectReader& parent, Problems& problems, const std::string& hint = "") {
  robots::WaypointPath path;
  ArrayReader waypoints = parent.array("waypoints", 100000);
  if (parent.present() && waypoints.size() == 0)
    problems.add(parent.path() + "/waypoints", "expected at least one waypoint {t_s, position_m, yaw_deg}" + hint);
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    ObjectReader w = waypoints.object(i);
    robots::Waypoint wp;
    wp.time = sim::from_seconds(w.number("t_s", 0.0, Range::closed(0.0, 1e7)));
    wp.position_m = w.vector3("position_m", wp.position_m, Range::closed(-1e6, 1e6));
    wp.yaw_rad = w.number("yaw_deg", 0.0, Range::closed(-36000.0, 36000.0)) * kDeg;
    wp.pitch_rad = w.number("pitch_deg", 0.0, Range::closed(-90.0, 90.0)) * kDeg;
    wp.roll_rad = w.number("roll_deg", 0.0, Range::closed(-180.0, 180.0)) * kDeg;
    if (!path.waypoints.empty() && wp.time <= path.waypoints.back().time)
      problems.add(w.path() + "/t_s", "expected a time after the previous waypoint's");
    w.finish();
    path.waypoints.push_back(wp);
  }
  return path;
}

}  // namespace

robots::WalkerParams read_walker(ObjectReader& robot, const std::string& name, Problems& problems) {
  const std::size_t before = problems.messages.size();
  robots::WalkerParams w;
  w.name = name;
  const Eigen::Vector3d position = robot.vector3("position_m", Eigen::Vector3d::Zero(), Range::closed(-1e6, 1e6));
  w.start_xy_m = position.head<2>();
  w.start_yaw_rad = robot.number("yaw_deg", 0.0, Range::closed(-360.0, 360.0)) * kDeg;

  ObjectReader body = robot.object("walker");
  w.legs = static_cast<int>(body.integer("legs", w.legs, 0, 64));
  w.body_length_m = body.number("body_length_m", w.body_length_m, Range::any());
  w.body_width_m = body.number("body_width_m", w.body_width_m, Range::any());
  w.body_height_m = body.number("body_height_m", w.body_height_m, Range::any());
  w.body_mass_kg = body.number("body_mass_kg", w.body_mass_kg, Range::any());
  w.hip_radius_m = body.number("hip_radius_m", w.hip_radius_m, Range::any());
  w.hip_mass_kg = body.number("hip_mass_kg", w.hip_mass_kg, Range::any());
  w.leg_length_m = body.number("leg_length_m", w.leg_length_m, Range::any());
  w.leg_radius_m = body.number("leg_radius_m", w.leg_radius_m, Range::any());
  w.leg_mass_kg = body.number("leg_mass_kg", w.leg_mass_kg, Range::any());
  w.foot_friction = body.number("foot_friction", w.foot_friction, Range::any());
  w.motor_gain_per_s = body.number("motor_gain_per_s", w.motor_gain_per_s, Range::any());
  w.motor_max_torque_nm = body.number("motor_max_torque_nm", w.motor_max_torque_nm, Range::any());
  w.drop_height_m = body.number("drop_height_m", w.drop_height_m, Range::any());
  body.finish();

  ObjectReader gait = robot.object("gait");
  const double frequency = gait.number("frequency_hz", 10.0, Range::any());
  const double swing = gait.number("swing_amplitude_rad", 0.3, Range::any());
  const double lift = gait.number("lift_amplitude_rad", 0.25, Range::any());
  ArrayReader legs = gait.array("legs", 64);
  if (legs.size() > 0) {
    w.gait.clear();
    for (std::size_t i = 0; i < legs.size(); ++i) {
      ObjectReader leg = legs.object(i);
      robots::LegGait g;
      g.swing = read_oscillator(leg.object("swing"), robots::Oscillator{});
      g.lift = read_oscillator(leg.object("lift"), robots::Oscillator{});
      leg.finish();
      w.gait.push_back(g);
    }
  } else if (w.legs >= 2 && w.legs % 2 == 0 && w.legs <= 64) {
    w.gait = robots::trot_gait(w.legs, frequency, swing, lift);
  }
  gait.finish();
  add_field_problems(problems, robot.path() + "/walker", before, w.validate());
  return w;
}

ControlMode read_control(ObjectReader& robot) {
  return robot.choice("control", "script", {"script", "mission"}) == "mission" ? ControlMode::mission : ControlMode::script;
}

QuadrotorConfig read_quadrotor(ObjectReader& robot, const std::string& name, Problems& problems, ControlMode control) {
  const std::size_t before = problems.messages.size();
  QuadrotorConfig q;
  robots::QuadrotorParams& p = q.params;
  p.name = name;
  p.start_position_m = robot.vector3("position_m", p.start_position_m, Range::closed(-1e6, 1e6));
  p.start_yaw_rad = robot.number("yaw_deg", 0.0, Range::closed(-360.0, 360.0)) * kDeg;
  p.start_velocity_m_s = robot.vector3("linear_velocity_m_s", p.start_velocity_m_s, Range::closed(-1e4, 1e4));
  p.start_body_rates_rad_s = robot.vector3("body_rates_rad_s", p.start_body_rates_rad_s, Range::closed(-1e4, 1e4));

  ObjectReader a = robot.object("airframe");
  auto& f = p.airframe;
  f.mass_kg = a.number("mass_kg", f.mass_kg, Range::any());
  f.arm_length_m = a.number("arm_length_m", f.arm_length_m, Range::any());
  f.inertia_kg_m2 = a.vector3("inertia_kg_m2", f.inertia_kg_m2);
  f.frame_size_m = a.vector3("frame_size_m", f.frame_size_m);
  f.thrust_coefficient_n_s2 = a.number("thrust_coefficient_n_s2", f.thrust_coefficient_n_s2, Range::any());
  f.torque_per_thrust_m = a.number("torque_per_thrust_m", f.torque_per_thrust_m, Range::any());
  f.max_thrust_per_rotor_n = a.number("max_thrust_per_rotor_n", f.max_thrust_per_rotor_n, Range::any());
  f.motor_time_constant_s = a.number("motor_time_constant_s", f.motor_time_constant_s, Range::any());
  f.rotor_radius_m = a.number("rotor_radius_m", f.rotor_radius_m, Range::any());
  f.air_density_kg_m3 = a.number("air_density_kg_m3", f.air_density_kg_m3, Range::any());
  a.finish();

  ObjectReader c = robot.object("controller");
  auto& g = p.controller;
  g.position = read_axis_gains(c.object("position"), g.position);
  g.attitude = read_axis_gains(c.object("attitude"), g.attitude);
  g.rate = read_axis_gains(c.object("rate"), g.rate);
  g.max_tilt_rad = c.number("max_tilt_rad", g.max_tilt_rad, Range::any());
  g.max_rate_rad_s = c.number("max_rate_rad_s", g.max_rate_rad_s, Range::any());
  g.max_acceleration_m_s2 = c.number("max_acceleration_m_s2", g.max_acceleration_m_s2, Range::any());
  c.finish();
  add_field_problems(problems, robot.path(), before, p.validate());

  if (control == ControlMode::mission) {
    if (robot.has("command"))
      problems.add(robot.path() + "/command", "a quadrotor with \"control\": \"mission\" is commanded by the mission; remove this key");
    robot.object("command");  // known: reported above, not again as an unknown key
    q.command = robots::PositionCommand{p.start_position_m, p.start_yaw_rad};
    return q;
  }
  ObjectReader cmd = robot.object("command");
  const std::string mode = cmd.choice("mode", "position", {"position", "attitude", "rates", "motors", "waypoints"});
  const double yaw = cmd.number("yaw_deg", p.start_yaw_rad / kDeg, Range::closed(-360.0, 360.0)) * kDeg;
  const double thrust = cmd.number("thrust_n", f.mass_kg * 9.81, Range::closed(0.0, 1e3));
  if (mode == "position") {
    q.command = robots::PositionCommand{cmd.vector3("position_m", p.start_position_m, Range::closed(-1e6, 1e6)), yaw};
  } else if (mode == "attitude") {
    q.command = robots::AttitudeCommand{cmd.number("roll_deg", 0.0, Range::closed(-90.0, 90.0)) * kDeg,
                                        cmd.number("pitch_deg", 0.0, Range::closed(-90.0, 90.0)) * kDeg, yaw, thrust};
  } else if (mode == "waypoints") {
    const std::size_t before_path = problems.messages.size();
    robots::PathCommand path{read_waypoint_path(cmd, problems)};
    add_field_problems(problems, cmd.path(), before_path, path.path.validate());
    q.command = path;
  } else if (mode == "rates") {
    q.command = robots::RateCommand{cmd.vector3("body_rates_rad_s", Eigen::Vector3d::Zero(), Range::closed(-100.0, 100.0)), thrust};
  } else {
    robots::MotorCommand m;
    const double each = cmd.number("thrust_per_rotor_n", thrust / 4.0, Range::closed(0.0, 100.0));
    m.thrusts_n.fill(each);
    q.command = m;
  }
  cmd.finish();
  return q;
}

robots::RigParams read_rig(ObjectReader& robot, const std::string& name, Problems& problems, ControlMode control) {
  const std::size_t before = problems.messages.size();
  robots::RigParams r;
  r.name = name;
  r.body_size_m = robot.vector3("body_size_m", r.body_size_m);
  if (control == ControlMode::mission) {
    if (robot.has("waypoints"))
      problems.add(robot.path() + "/waypoints", "a rig with \"control\": \"mission\" follows the mission's commands, not waypoints; remove this key");
    robot.array("waypoints", 100000);  // known: reported above, not again as an unknown key
    const Eigen::Vector3d position = robot.vector3("position_m", Eigen::Vector3d::Zero(), Range::closed(-1e6, 1e6));
    const double yaw = robot.number("yaw_deg", 0.0, Range::closed(-360.0, 360.0)) * kDeg;
    r.start = sim::Pose{position, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))};
  } else {
    r.path = read_waypoint_path(robot, problems, " (or \"control\": \"mission\" to follow a mission's commands instead)");
  }
  add_field_problems(problems, robot.path(), before, r.validate());
  return r;
}

robots::RadioParams read_radio(ObjectReader o, Problems& problems) {
  const std::size_t before = problems.messages.size();
  robots::RadioParams r;
  r.bitrate_bps = o.number("bitrate_bps", r.bitrate_bps, Range::closed(1.0, 1e12));
  r.header_bits_per_packet = o.integer("header_bits_per_packet", r.header_bits_per_packet, 0, 1'000'000);
  r.payload_bits_per_packet = o.integer("payload_bits_per_packet", r.payload_bits_per_packet, 1, 1'000'000'000);
  r.latency = sim::from_seconds(o.number("latency_s", 0.0, Range::closed(0.0, 3600.0)));
  r.loss_probability = o.number("loss_probability", r.loss_probability, Range{0.0, 1.0, false, true});
  r.max_retries = static_cast<int>(o.integer("max_retries", r.max_retries, 0, 100));
  o.finish();
  add_field_problems(problems, o.path(), before, r.validate());
  return r;
}

std::optional<robots::AltimeterParams> read_altimeter(ObjectReader o, Problems& problems) {
  const std::size_t before = problems.messages.size();
  robots::AltimeterParams p;
  const bool enabled = o.boolean("enabled", false);
  p.rate_hz = o.number("rate_hz", p.rate_hz, Range::left_open(0.0, 1000.0));
  p.noise_sigma_m = o.number("noise_sigma_m", p.noise_sigma_m, Range::closed(0.0, 1.0));
  p.min_range_m = o.number("min_range_m", p.min_range_m, Range::closed(0.0, 100.0));
  p.max_range_m = o.number("max_range_m", p.max_range_m, Range::left_open(0.0, 100.0));
  o.finish();
  add_field_problems(problems, o.path(), before, p.validate());
  if (!enabled) return std::nullopt;
  return p;
}

std::optional<ImuConfig> read_imu(ObjectReader o, bool enabled_by_default, Problems& problems) {
  const std::size_t before = problems.messages.size();
  ImuConfig c;
  const bool enabled = o.boolean("enabled", enabled_by_default);
  auto& p = c.params;
  p.rate_hz = o.number("rate_hz", p.rate_hz, Range::left_open(0.0, 1e5));
  p.gyro_noise_density_rad_s_rt_hz = o.number("gyro_noise_density_rad_s_rt_hz", p.gyro_noise_density_rad_s_rt_hz, Range::non_negative());
  p.accel_noise_density_m_s2_rt_hz = o.number("accel_noise_density_m_s2_rt_hz", p.accel_noise_density_m_s2_rt_hz, Range::non_negative());
  p.gyro_bias_walk_rad_s2_rt_hz = o.number("gyro_bias_walk_rad_s2_rt_hz", p.gyro_bias_walk_rad_s2_rt_hz, Range::non_negative());
  p.accel_bias_walk_m_s3_rt_hz = o.number("accel_bias_walk_m_s3_rt_hz", p.accel_bias_walk_m_s3_rt_hz, Range::non_negative());
  p.gyro_range_rad_s = o.number("gyro_range_rad_s", p.gyro_range_rad_s, Range::positive());
  p.accel_range_m_s2 = o.number("accel_range_m_s2", p.accel_range_m_s2, Range::positive());
  // MPU-9250 datasheet: 3.2 mA (gyro + accelerometer, normal mode) at 2.5 V.
  c.power_w = o.number("power_w", 3.2e-3 * 2.5, Range::closed(0.0, 10.0));
  o.finish();
  add_field_problems(problems, o.path(), before, p.validate());
  if (!enabled) return std::nullopt;
  return c;
}

}  // namespace mite::scenarios
