#pragma once
// A scripted path of timed waypoints, as a plain function of time: position by a cubic Hermite
// spline with Catmull-Rom tangents for uneven timing, m_i = (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]),
// and zero velocity at the first and last waypoints (the carrier starts and stops at rest).
// Heading is yaw, pitch and roll, each interpolated by the same spline (angles are taken as
// written, not wrapped, so 0 -> 6.283 is a full turn), composed as Rz(yaw) Ry(pitch) Rx(roll).
// Both are continuous in value and rate. Before the first waypoint and after the last, the
// path holds still there.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/problems.hpp"
#include "sim/time.hpp"

namespace mite::robots {

struct Waypoint {
  sim::Time time = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;  // positive pitches the nose down (about +y)
  double roll_rad = 0.0;
};

struct WaypointPath {
  std::vector<Waypoint> waypoints;  // at least one, times >= 0 and strictly increasing

  sim::Problems validate() const;  // fields waypoints/<i>/time, ...
};

struct PathSample {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world from carrier
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_m_s2 = Eigen::Vector3d::Zero();  // the spline's; it jumps at waypoints
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  // world frame
};

// The path at time `t`. The path must be valid (validate() empty).
PathSample path_at(const WaypointPath& path, sim::Time t);

}  // namespace mite::robots
