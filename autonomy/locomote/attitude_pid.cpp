#include "autonomy/locomote/attitude_pid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mite::locomote {
namespace {

void require_ordered_gains(sim::Problems& problems, std::string_view min_name, const PidGains& minimum,
                           std::string_view max_name, const PidGains& maximum) {
  const std::string lo(min_name), hi(max_name);
  sim::require_ordered(problems, lo + "/kp", minimum.kp, hi + "/kp", maximum.kp);
  sim::require_ordered(problems, lo + "/ki", minimum.ki, hi + "/ki", maximum.ki);
  sim::require_ordered(problems, lo + "/kd", minimum.kd, hi + "/kd", maximum.kd);
  sim::append_nested(problems, lo, minimum.validate());
}

void put(Eigen::VectorXd& v, Eigen::Index at, const PidGains& g) {
  v(at) = g.kp;
  v(at + 1) = g.ki;
  v(at + 2) = g.kd;
}

PidGains take(const Eigen::VectorXd& v, Eigen::Index at) { return PidGains{v(at), v(at + 1), v(at + 2), PidGains{}.integral_limit}; }

}  // namespace

sim::Problems AttitudePidGains::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "roll", roll.validate());
  sim::append_nested(problems, "pitch", pitch.validate());
  sim::append_nested(problems, "yaw", yaw.validate());
  return problems;
}

sim::Problems AttitudePidSearchSpace::validate() const {
  sim::Problems problems;
  require_ordered_gains(problems, "min_gains", min_gains, "max_gains", max_gains);
  require_ordered_gains(problems, "min_yaw_gains", min_yaw_gains, "max_yaw_gains", max_yaw_gains);
  return problems;
}

Box AttitudePidSearchSpace::bounds() const {
  sim::throw_if_any(validate(), "AttitudePidSearchSpace");
  const Eigen::Index d = dimensions();
  Box box{Eigen::VectorXd(d), Eigen::VectorXd(d)};
  const Eigen::Index yaw_at = d - 3;
  for (Eigen::Index at = 0; at < yaw_at; at += 3) {
    put(box.lower, at, min_gains);
    put(box.upper, at, max_gains);
  }
  put(box.lower, yaw_at, min_yaw_gains);
  put(box.upper, yaw_at, max_yaw_gains);
  return box;
}

Eigen::VectorXd AttitudePidSearchSpace::to_vector(const AttitudePidGains& gains) const {
  const bool same = gains.roll.kp == gains.pitch.kp && gains.roll.ki == gains.pitch.ki && gains.roll.kd == gains.pitch.kd;
  if (shared_roll_pitch && !same)
    throw std::invalid_argument("AttitudePidSearchSpace::to_vector: roll and pitch gains differ but are shared");
  Eigen::VectorXd v(dimensions());
  put(v, 0, gains.roll);
  if (!shared_roll_pitch) put(v, 3, gains.pitch);
  put(v, dimensions() - 3, gains.yaw);
  return v;
}

AttitudePidGains AttitudePidSearchSpace::from_vector(const Eigen::VectorXd& parameters) const {
  if (parameters.size() != dimensions())
    throw std::invalid_argument("AttitudePidSearchSpace::from_vector: expected " + std::to_string(dimensions()) +
                                " parameters, got " + std::to_string(parameters.size()));
  AttitudePidGains gains;
  gains.roll = take(parameters, 0);
  gains.pitch = shared_roll_pitch ? gains.roll : take(parameters, 3);
  gains.yaw = take(parameters, dimensions() - 3);
  return gains;
}

}  // namespace mite::locomote
