#include "robots/waypoint_path.hpp"

#include <algorithm>

namespace mite::robots {

namespace {

// Waypoint values as one vector: x, y, z, yaw, pitch, roll.
using Values = Eigen::Matrix<double, 6, 1>;

Values values_of(const Waypoint& w) {
  Values v;
  v << w.position_m, w.yaw_rad, w.pitch_rad, w.roll_rad;
  return v;
}

Values tangent_at(const std::vector<Waypoint>& w, std::size_t i) {
  if (i == 0 || i + 1 == w.size()) return Values::Zero();
  const double span = sim::to_seconds(w[i + 1].time - w[i - 1].time);
  return (values_of(w[i + 1]) - values_of(w[i - 1])) / span;
}

Eigen::Quaterniond orientation_of(double yaw, double pitch, double roll) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

PathSample sample_from(const Values& v, const Values& rate, const Values& second = Values::Zero()) {
  PathSample s;
  s.position_m = v.head<3>();
  s.velocity_m_s = rate.head<3>();
  s.acceleration_m_s2 = second.head<3>();
  const double yaw = v[3], pitch = v[4], roll = v[5];
  s.orientation = orientation_of(yaw, pitch, roll);
  // Each Euler rate turns about its axis as it lies after the rotations before it.
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.angular_velocity_rad_s = rate[3] * Eigen::Vector3d::UnitZ() + rate[4] * (rz * Eigen::Vector3d::UnitY()) +
                             rate[5] * (rz * ry * Eigen::Vector3d::UnitX());
  return s;
}

}  // namespace

sim::Problems WaypointPath::validate() const {
  sim::Problems problems;
  if (waypoints.empty()) problems.push_back("waypoints: expected at least 1 waypoint, got none");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    const std::string at = "waypoints/" + std::to_string(i) + "/";
    if (w.time < 0) problems.push_back(at + "time: expected a time >= 0, got " + std::to_string(w.time) + " ns");
    if (i > 0 && w.time <= waypoints[i - 1].time)
      problems.push_back(at + "time: expected a time after the previous waypoint's, got " + std::to_string(w.time) +
                         " ns");
    for (int k = 0; k < 3; ++k) sim::require_finite(problems, at + "position_m/" + std::to_string(k), w.position_m[k]);
    sim::require_finite(problems, at + "yaw_rad", w.yaw_rad);
    sim::require_finite(problems, at + "pitch_rad", w.pitch_rad);
    sim::require_finite(problems, at + "roll_rad", w.roll_rad);
  }
  return problems;
}

PathSample path_at(const WaypointPath& path, sim::Time t) {
  const std::vector<Waypoint>& w = path.waypoints;
  if (t <= w.front().time) return sample_from(values_of(w.front()), Values::Zero());
  if (t >= w.back().time) return sample_from(values_of(w.back()), Values::Zero());
  // First waypoint strictly after t; t lies in [w[i-1], w[i]).
  const auto after = std::upper_bound(w.begin(), w.end(), t, [](sim::Time x, const Waypoint& p) { return x < p.time; });
  const std::size_t i = static_cast<std::size_t>(after - w.begin());
  const Waypoint& a = w[i - 1];
  const Waypoint& b = w[i];
  const double h = sim::to_seconds(b.time - a.time);
  const double s = static_cast<double>(t - a.time) / static_cast<double>(b.time - a.time);
  const Values p0 = values_of(a), p1 = values_of(b);
  const Values m0 = tangent_at(w, i - 1) * h, m1 = tangent_at(w, i) * h;  // per unit s
  const double s2 = s * s, s3 = s2 * s;
  const Values value = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  const Values rate = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
  const Values second = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  return sample_from(value, rate, second);
}

}  // namespace mite::robots
