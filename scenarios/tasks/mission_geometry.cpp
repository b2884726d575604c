#include "scenarios/tasks/mission_geometry.hpp"

#include <cmath>

#include "render/camera.hpp"

namespace mite::scenarios {

Eigen::Isometry3d world_from_body(const estimate::EstimatedState& state) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = state.world_from_body.normalized().toRotationMatrix();
  pose.translation() = state.position_m;
  return pose;
}

Eigen::Isometry3d world_from_optical(const Eigen::Isometry3d& world_from_body, const robots::CameraMount& mount) {
  const Eigen::Isometry3d body_from_camera = robots::world_from_camera(sim::Pose{}, mount);
  return world_from_body * body_from_camera * Eigen::Isometry3d(render::body_from_optical());
}

double ground_yaw(const Eigen::Quaterniond& world_from_body) {
  const Eigen::Vector3d forward = world_from_body * Eigen::Vector3d::UnitX();
  return std::atan2(forward.y(), forward.x());
}

estimate::EstimatedState on_floor(const estimate::EstimatedState& state, double floor_height_m) {
  estimate::EstimatedState level = state;
  level.position_m.z() = floor_height_m;
  level.velocity_m_s.z() = 0.0;
  level.world_from_body = Eigen::Quaterniond(Eigen::AngleAxisd(ground_yaw(state.world_from_body), Eigen::Vector3d::UnitZ()));
  return level;
}

Eigen::Isometry3d on_floor(const Eigen::Isometry3d& world_from_body, double floor_height_m) {
  Eigen::Isometry3d level = Eigen::Isometry3d::Identity();
  level.rotate(Eigen::AngleAxisd(ground_yaw(Eigen::Quaterniond(world_from_body.rotation())), Eigen::Vector3d::UnitZ()));
  level.translation() << world_from_body.translation().x(), world_from_body.translation().y(), floor_height_m;
  return level;
}

explore::GroundCamera ground_camera(const MissionConfig& m) {
  return {m.camera_width, m.camera_height, m.fx, m.fy, m.cx, m.cy, m.camera_range_m};
}

explore::GridSpec grid_spec(const MissionConfig& m) { return {m.arena_min_m, m.arena_max_m, m.cell_m}; }

std::vector<explore::Footprint> obstacle_footprints(const std::vector<sim::ObstacleSpec>& obstacles) {
  std::vector<explore::Footprint> out;
  for (const sim::ObstacleSpec& o : obstacles) {
    explore::Footprint f;
    f.centre_m = o.pose.position.head<2>();
    if (o.shape.kind == sim::ShapeKind::box) {
      f.kind = explore::Footprint::Kind::box;
      f.half_size_m = o.shape.size.head<2>() / 2.0;
      f.yaw_rad = ground_yaw(o.pose.orientation);
    } else {
      f.kind = explore::Footprint::Kind::circle;
      f.radius_m = o.shape.radius;
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace mite::scenarios
