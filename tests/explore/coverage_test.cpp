#include "autonomy/explore/coverage.hpp"

#include <gtest/gtest.h>

namespace mite::explore {
namespace {

GridMap floor_grid() {  // 4 m x 4 m, 0.1 m cells
  GridSpec spec;
  spec.max_m = {4.0, 4.0};
  return make_grid(spec);
}

// 64 x 48 pixels, 90 degrees across: x / z spans [-1, 1), y / z [-0.75, 0.75).
GroundCamera camera(double max_range_m) {
  GroundCamera c;
  c.width = 64;
  c.height = 48;
  c.fx = c.fy = 32;
  c.cx = 31.5;
  c.cy = 23.5;
  c.max_range_m = max_range_m;
  return c;
}

// Optical axes as world columns: x right, y down, z forward.
Eigen::Isometry3d pose(const Eigen::Vector3d& right, const Eigen::Vector3d& down, const Eigen::Vector3d& forward,
                       const Eigen::Vector3d& position) {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear().col(0) = right;
  world_from_camera.linear().col(1) = down;
  world_from_camera.linear().col(2) = forward;
  world_from_camera.translation() = position;
  return world_from_camera;
}

Eigen::Isometry3d looking_down(double x, double y, double height) {
  return pose({1, 0, 0}, {0, -1, 0}, {0, 0, -1}, {x, y, height});
}

TEST(Coverage, LookingDownMarksTheImageRectangle) {
  GridMap map = floor_grid();
  const double x0 = 2.02, y0 = 2.02;  // the rectangle's edges fall between cell centres
  const sim::OpCounts ops = mark_seen(map, looking_down(x0, y0, 1.0), camera(2.0));
  int seen = 0;
  for (int index = 0; index < static_cast<int>(map.cells.size()); ++index) {
    const Eigen::Vector2d c = cell_centre(map, cell_at(map, index));
    // Image x is world x; image y (down) is world -y: the footprint is x0 + [-1, 1), y0 - (-0.75, 0.75].
    const bool inside = c.x() - x0 >= -1.0 && c.x() - x0 < 1.0 && y0 - c.y() >= -0.75 && y0 - c.y() < 0.75;
    EXPECT_EQ(map.seen[index] != 0, inside) << c.transpose();
    EXPECT_EQ(map.cells[index], inside ? Cell::free : Cell::unknown);
    seen += inside;
  }
  EXPECT_EQ(seen, 20 * 15);
  EXPECT_GT(ops.macs_fp32, 0);
  EXPECT_GT(ops.comparisons, 0);
}

TEST(Coverage, MaxRangeCutsTheFootprint) {
  GridMap map = floor_grid();
  mark_seen(map, looking_down(2.02, 2.02, 1.0), camera(1.2));  // ground within 0.663 m of the foot
  for (int index = 0; index < static_cast<int>(map.cells.size()); ++index) {
    const Eigen::Vector2d c = cell_centre(map, cell_at(map, index));
    const double range = std::sqrt((c - Eigen::Vector2d(2.02, 2.02)).squaredNorm() + 1.0);
    if (map.seen[index]) {
      EXPECT_LE(range, 1.2) << c.transpose();
    }
    if (range < 1.19 && std::abs(c.x() - 2.02) < 0.7 && std::abs(c.y() - 2.02) < 0.7) {
      EXPECT_TRUE(map.seen[index]);
    }
  }
  EXPECT_TRUE(map.seen[cell_index(map, *cell_of(map, {2.6, 2.02}))]);
  EXPECT_FALSE(map.seen[cell_index(map, *cell_of(map, {2.72, 2.02}))]);
}

TEST(Coverage, LookingForwardSeesAheadOnly) {
  GridMap map = floor_grid();
  const Eigen::Vector3d camera_at{1.02, 2.02, 0.1};
  mark_seen(map, pose({0, -1, 0}, {0, 0, -1}, {1, 0, 0}, camera_at), camera(1.5));  // facing +x
  int seen = 0;
  for (int index = 0; index < static_cast<int>(map.cells.size()); ++index) {
    if (!map.seen[index]) continue;
    ++seen;
    const Eigen::Vector2d c = cell_centre(map, cell_at(map, index));
    const double ahead = c.x() - camera_at.x();
    EXPECT_GT(ahead, 0) << c.transpose();                                  // nothing behind
    EXPECT_LE(std::hypot(ahead, c.y() - camera_at.y(), 0.1), 1.5);        // nothing beyond range
    EXPECT_LE(std::abs(c.y() - camera_at.y()), ahead * 1.0 + 1e-12);       // inside the 90 degrees
    EXPECT_GE(ahead, 0.1 * 32 / 24.0 - 1e-12);  // the lowest image row sees the ground 0.133 m ahead
  }
  EXPECT_GT(seen, 50);
  EXPECT_TRUE(map.seen[cell_index(map, *cell_of(map, {2.0, 2.02}))]);
  EXPECT_FALSE(map.seen[cell_index(map, *cell_of(map, {0.5, 2.02}))]);
  EXPECT_FALSE(map.seen[cell_index(map, *cell_of(map, {2.7, 2.02}))]);
}

TEST(Coverage, BlockedCellsHideWhatIsBehindThem) {
  GridMap map = floor_grid();
  for (int row = 0; row < map.rows; ++row) map.cells[cell_index(map, {15, row})] = Cell::blocked;  // x 1.5..1.6
  mark_seen(map, pose({0, -1, 0}, {0, 0, -1}, {1, 0, 0}, {1.02, 2.02, 0.1}), camera(1.5));
  EXPECT_TRUE(map.seen[cell_index(map, *cell_of(map, {1.45, 2.02}))]);
  for (int index = 0; index < static_cast<int>(map.cells.size()); ++index) {
    if (cell_at(map, index).x() >= 15) {
      EXPECT_FALSE(map.seen[index]) << cell_at(map, index).transpose();
    }
    if (map.cells[index] == Cell::blocked) {
      EXPECT_EQ(map.seen[index], 0);
    }
  }
}

TEST(Coverage, StandingOnABlockedCellDoesNotBlind) {
  GridMap map = floor_grid();
  map.cells[cell_index(map, *cell_of(map, {1.02, 2.02}))] = Cell::blocked;  // a bump where it stands
  mark_seen(map, pose({0, -1, 0}, {0, 0, -1}, {1, 0, 0}, {1.02, 2.02, 0.1}), camera(1.5));
  EXPECT_TRUE(map.seen[cell_index(map, *cell_of(map, {2.0, 2.02}))]);
}

TEST(Coverage, SeeingTwiceCountsLessAndChangesNothing) {
  GridMap map = floor_grid();
  const sim::OpCounts first = mark_seen(map, looking_down(2.02, 2.02, 1.0), camera(2.0));
  const GridMap after_first = map;
  const sim::OpCounts second = mark_seen(map, looking_down(2.02, 2.02, 1.0), camera(2.0));
  EXPECT_EQ(map.seen, after_first.seen);
  EXPECT_LT(second.macs_fp32, first.macs_fp32);  // seen cells are skipped
}

}  // namespace
}  // namespace mite::explore
