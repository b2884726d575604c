#include "autonomy/explore/coverage.hpp"

#include <algorithm>
#include <cmath>

#include "autonomy/explore/grid_search.hpp"

namespace mite::explore {

sim::OpCounts mark_seen(GridMap& map, const Eigen::Isometry3d& world_from_camera, const GroundCamera& camera) {
  sim::OpCounts ops;
  const Eigen::Matrix3d camera_from_world = world_from_camera.linear().transpose();
  const Eigen::Vector3d offset = -(camera_from_world * world_from_camera.translation());
  const Eigen::Vector2d foot = world_from_camera.translation().head<2>();
  // The camera's own cell never hides anything: a bump marks the cells around the robot blocked,
  // and the robot must not go blind for standing on one.
  const Eigen::Vector2i foot_cell{static_cast<int>(std::floor((foot.x() - map.spec.min_m.x()) / map.spec.cell_m)),
                                  static_cast<int>(std::floor((foot.y() - map.spec.min_m.y()) / map.spec.cell_m))};
  const double range = camera.max_range_m;
  if (!(range > 0)) return ops;
  const auto index = [&](double v, double lo, int n) {
    return static_cast<int>(std::clamp(std::floor((v - lo) / map.spec.cell_m), 0.0, n - 1.0));
  };
  const int col_lo = index(foot.x() - range, map.spec.min_m.x(), map.cols);
  const int col_hi = index(foot.x() + range, map.spec.min_m.x(), map.cols);
  const int row_lo = index(foot.y() - range, map.spec.min_m.y(), map.rows);
  const int row_hi = index(foot.y() + range, map.spec.min_m.y(), map.rows);
  const double u_hi = camera.width - 0.5, v_hi = camera.height - 0.5;
  for (int row = row_lo; row <= row_hi; ++row) {
    for (int col = col_lo; col <= col_hi; ++col) {
      const int cell = cell_index(map, {col, row});
      ++ops.comparisons;
      if (map.cells[cell] == Cell::blocked || map.seen[cell]) continue;  // nothing to learn there
      const Eigen::Vector2d ground = cell_centre(map, {col, row});
      const Eigen::Vector3d p =
          camera_from_world.col(0) * ground.x() + camera_from_world.col(1) * ground.y() + offset;
      ops.macs_fp32 += 6 + 3;
      ops.elementwise_ops += 3;
      ops.comparisons += 2;
      if (!(p.z() > 0) || p.squaredNorm() > range * range) continue;
      const double u = camera.fx * (p.x() / p.z()) + camera.cx, v = camera.fy * (p.y() / p.z()) + camera.cy;
      ops.macs_fp32 += 2;
      ops.elementwise_ops += 2;
      ops.comparisons += 4;
      if (!(u >= -0.5 && u < u_hi && v >= -0.5 && v < v_hi)) continue;
      const bool visible = detail::walk_segment(map, foot, ground, [&](const Eigen::Vector2i& passed) {
        ++ops.comparisons;
        ++ops.elementwise_ops;
        return !in_grid(map, passed) || passed == foot_cell || map.cells[cell_index(map, passed)] != Cell::blocked;
      });
      if (!visible) continue;
      map.seen[cell] = 1;
      map.cells[cell] = Cell::free;
    }
  }
  return ops;
}

}  // namespace mite::explore
