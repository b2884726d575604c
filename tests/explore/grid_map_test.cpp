#include "autonomy/explore/grid_map.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace mite::explore {
namespace {

GridMap arena(double cell = 0.1) {
  GridSpec spec;
  spec.min_m = {-1.0, -0.5};
  spec.max_m = {2.0, 1.5};
  spec.cell_m = cell;
  return make_grid(spec);
}

bool blocked(const GridMap& map, const Eigen::Vector2d& point) {
  return map.cells[cell_index(map, *cell_of(map, point))] == Cell::blocked;
}

TEST(GridMap, SizeIndexAndBounds) {
  const GridMap map = arena();
  EXPECT_EQ(map.cols, 30);  // 3.0 / 0.1, no sliver cell from rounding
  EXPECT_EQ(map.rows, 20);
  EXPECT_EQ(map.cells.size(), 600u);
  EXPECT_EQ(*cell_of(map, {-1.0, -0.5}), Eigen::Vector2i(0, 0));
  EXPECT_EQ(*cell_of(map, {-0.95, -0.41}), Eigen::Vector2i(0, 0));
  EXPECT_EQ(*cell_of(map, {0.05, 0.05}), Eigen::Vector2i(10, 5));
  EXPECT_EQ(*cell_of(map, {2.0, 1.5}), Eigen::Vector2i(29, 19));  // the max edge is the last cell
  EXPECT_FALSE(cell_of(map, {-1.0001, 0.0}));
  EXPECT_FALSE(cell_of(map, {0.0, 1.5001}));
  EXPECT_FALSE(cell_of(map, {std::nan(""), 0.0}));
  EXPECT_TRUE(cell_centre(map, {10, 5}).isApprox(Eigen::Vector2d(0.05, 0.05)));
  EXPECT_EQ(cell_index(map, {3, 2}), 63);
  EXPECT_EQ(cell_at(map, 63), Eigen::Vector2i(3, 2));
  EXPECT_FALSE(in_grid(map, {30, 0}));
  EXPECT_FALSE(in_grid(map, {0, -1}));
  EXPECT_TRUE(in_grid(map, {29, 19}));
}

TEST(GridMap, PartialCellIsWhole) {
  GridSpec spec;
  spec.max_m = {1.05, 0.3};
  EXPECT_EQ(make_grid(spec).cols, 11);
  EXPECT_EQ(make_grid(spec).rows, 3);
}

TEST(GridMap, ValidateNamesTheField) {
  GridSpec spec;
  spec.cell_m = 0;
  ASSERT_EQ(spec.validate().size(), 1u);
  EXPECT_NE(spec.validate()[0].find("cell_m"), std::string::npos);
  spec.cell_m = 0.1;
  spec.max_m = {1.0, -1.0};
  ASSERT_EQ(spec.validate().size(), 1u);
  EXPECT_NE(spec.validate()[0].find("max_m/1"), std::string::npos);
  spec.max_m = {1000.0, 1000.0};
  spec.cell_m = 0.01;  // 1e10 cells
  ASSERT_EQ(spec.validate().size(), 1u);
  EXPECT_NE(spec.validate()[0].find("at most"), std::string::npos);
  EXPECT_THROW(make_grid(spec), std::invalid_argument);
}

TEST(GridMap, CircleBlocksItsDiscGrownByInflation) {
  GridMap map = arena();
  Footprint pillar;  // centred on the cell centred at (0.55, 0.55); points below name cell centres
  pillar.kind = Footprint::Kind::circle;
  pillar.centre_m = {0.55, 0.55};
  pillar.radius_m = 0.2;
  const sim::OpCounts ops = mark_known_obstacles(map, {pillar}, 0.0);
  EXPECT_TRUE(blocked(map, {0.55, 0.55}));
  EXPECT_TRUE(blocked(map, {0.75, 0.55}));   // on the rim: 0 < 0.05
  EXPECT_TRUE(blocked(map, {0.75, 0.65}));   // 0.2236 - 0.2 < 0.05
  EXPECT_FALSE(blocked(map, {0.85, 0.55}));  // 0.3 - 0.2 >= 0.05
  EXPECT_FALSE(blocked(map, {0.85, 0.65}));
  EXPECT_FALSE(blocked(map, {0.55, 0.85}));
  EXPECT_EQ(std::count(map.cells.begin(), map.cells.end(), Cell::blocked), 21);  // 5x5 less 4 corners
  EXPECT_GT(ops.comparisons, 0);
  EXPECT_EQ(ops.macs_fp32, 2 * ops.comparisons);

  GridMap inflated = arena();
  mark_known_obstacles(inflated, {pillar}, 0.1);
  EXPECT_TRUE(blocked(inflated, {0.85, 0.55}));   // 0.1 < 0.15
  EXPECT_TRUE(blocked(inflated, {0.85, 0.65}));   // 0.116 < 0.15
  EXPECT_FALSE(blocked(inflated, {0.95, 0.55}));  // 0.2
  EXPECT_FALSE(blocked(inflated, {0.85, 0.75}));  // 0.161
}

TEST(GridMap, YawedBoxBlocksAlongItsDiagonal) {
  GridMap map = arena();
  Footprint wall;  // 1.0 m long, 0.04 m thin (thinner than a cell), turned 45 degrees
  wall.centre_m = {0.5, 0.5};
  wall.half_size_m = {0.5, 0.02};
  wall.yaw_rad = std::numbers::pi / 4;
  mark_known_obstacles(map, {wall}, 0.0);
  for (double s = -0.33; s <= 0.33; s += 0.05) {
    EXPECT_TRUE(blocked(map, Eigen::Vector2d(0.5 + s, 0.5 + s))) << s;  // along the wall
  }
  EXPECT_FALSE(blocked(map, {0.75, 0.25}));   // across the wall, 0.35 m off it
  EXPECT_FALSE(blocked(map, {0.25, 0.75}));
  EXPECT_FALSE(blocked(map, {0.95, 0.95}));   // beyond its end (0.354 m along each axis)
  EXPECT_FALSE(blocked(map, {0.5, -0.2}));
  // The same box unturned lies along x: the diagonal cells are free, the row is blocked.
  GridMap straight = arena();
  wall.yaw_rad = 0;
  mark_known_obstacles(straight, {wall}, 0.0);
  EXPECT_TRUE(blocked(straight, {0.1, 0.52}));
  EXPECT_TRUE(blocked(straight, {0.9, 0.52}));
  EXPECT_FALSE(blocked(straight, {0.75, 0.75}));
  EXPECT_FALSE(blocked(straight, {0.5, 0.65}));
}

TEST(GridMap, TinyObstacleBlocksItsCell) {
  GridMap map = arena();
  Footprint speck;
  speck.centre_m = {0.02, 0.02};
  speck.half_size_m = {0.001, 0.001};
  mark_known_obstacles(map, {speck}, 0.0);
  EXPECT_TRUE(blocked(map, {0.05, 0.05}));
  EXPECT_EQ(std::count(map.cells.begin(), map.cells.end(), Cell::blocked), 1);
}

TEST(GridMap, BumpBlocksDiscAndCoverageIgnoresBlocked) {
  GridMap map = arena();
  mark_blocked(map, {0.05, 0.05}, 0.12);  // centre and its 4 neighbours (0.1 away); diagonals 0.141
  EXPECT_EQ(std::count(map.cells.begin(), map.cells.end(), Cell::blocked), 5);
  EXPECT_TRUE(blocked(map, {0.15, 0.05}));
  EXPECT_FALSE(blocked(map, {0.15, 0.15}));
  EXPECT_EQ(coverage_fraction(map), 0.0);
  for (std::size_t i = 0; i < 119; ++i) map.seen[i] = 1;
  EXPECT_DOUBLE_EQ(coverage_fraction(map), 119.0 / 595.0);
  mark_blocked(map, {100.0, 100.0}, 0.12);  // outside the grid: nothing, no crash
  EXPECT_EQ(std::count(map.cells.begin(), map.cells.end(), Cell::blocked), 5);
}

}  // namespace
}  // namespace mite::explore
