#include "autonomy/explore/frontier.hpp"

#include <gtest/gtest.h>

namespace mite::explore {
namespace {

GridMap seen_grid(int cols, int rows) {  // every cell seen and free; tests carve unseen pockets
  GridSpec spec;
  spec.max_m = {0.1 * cols, 0.1 * rows};
  GridMap map = make_grid(spec);
  std::fill(map.seen.begin(), map.seen.end(), std::uint8_t{1});
  std::fill(map.cells.begin(), map.cells.end(), Cell::free);
  return map;
}

void unsee(GridMap& map, int col_lo, int col_hi, int row_lo, int row_hi) {
  for (int r = row_lo; r <= row_hi; ++r)
    for (int c = col_lo; c <= col_hi; ++c) {
      map.seen[cell_index(map, {c, r})] = 0;
      map.cells[cell_index(map, {c, r})] = Cell::unknown;
    }
}

void block(GridMap& map, int col_lo, int col_hi, int row_lo, int row_hi) {
  for (int r = row_lo; r <= row_hi; ++r)
    for (int c = col_lo; c <= col_hi; ++c) map.cells[cell_index(map, {c, r})] = Cell::blocked;
}

TEST(Frontier, NearestFrontierByPath) {
  GridMap map = seen_grid(40, 20);
  unsee(map, 20, 39, 0, 19);  // the east half is unseen: the frontier is column 19
  const GoalResult goal = next_frontier_goal(map, cell_centre(map, {5, 8}), {});
  ASSERT_TRUE(goal.goal_m);
  EXPECT_TRUE(goal.goal_m->isApprox(cell_centre(map, {19, 8})));
  EXPECT_TRUE(goal.path.found);
  EXPECT_NEAR(goal.path.grid_cost_m, 1.4, 1e-9);
  EXPECT_EQ(goal.path.waypoints_m.size(), 2u);
  EXPECT_GT(goal.ops.comparisons, 0);
}

TEST(Frontier, AWallMakesTheFartherFrontierNearer) {
  GridMap map = seen_grid(40, 20);
  unsee(map, 12, 14, 8, 10);   // pocket A, 7 cells east of the robot in straight line...
  block(map, 9, 9, 0, 18);     // ...behind a wall with its opening at row 19
  unsee(map, 0, 2, 0, 2);      // pocket B, about 7.6 cells away south-west, in the open
  const Eigen::Vector2d robot = cell_centre(map, {5, 9});
  const GoalResult goal = next_frontier_goal(map, robot, {});
  ASSERT_TRUE(goal.goal_m);
  const Eigen::Vector2i chosen = *cell_of(map, *goal.goal_m);
  EXPECT_LE(chosen.x(), 3) << chosen.transpose();
  EXPECT_LE(chosen.y(), 3) << chosen.transpose();
  // Without the wall pocket A's frontier is the nearest.
  for (int r = 0; r <= 18; ++r) map.cells[cell_index(map, {9, r})] = Cell::free;
  const GoalResult open = next_frontier_goal(map, robot, {});
  ASSERT_TRUE(open.goal_m);
  EXPECT_TRUE(open.goal_m->isApprox(cell_centre(map, {11, 9})));
}

TEST(Frontier, UnreachableFrontierIsSkipped) {
  GridMap map = seen_grid(40, 20);
  unsee(map, 12, 14, 8, 10);
  block(map, 10, 16, 6, 6);  // a closed ring around the pocket and its frontier cells
  block(map, 10, 16, 12, 12);
  block(map, 10, 10, 6, 12);
  block(map, 16, 16, 6, 12);
  unsee(map, 36, 39, 0, 19);
  const GoalResult goal = next_frontier_goal(map, cell_centre(map, {8, 9}), {});
  ASSERT_TRUE(goal.goal_m);  // the far frontier (column 35), not the ring's inside, 3 cells away
  EXPECT_EQ(cell_of(map, *goal.goal_m)->x(), 35);
  EXPECT_TRUE(goal.path.found);
}

TEST(Frontier, SmallClustersAndNearCellsAreIgnored) {
  GridMap map = seen_grid(40, 20);
  unsee(map, 10, 10, 9, 9);   // one unseen cell: its 4 frontier neighbours form a cluster of 4
  unsee(map, 30, 39, 0, 19);
  const Eigen::Vector2d robot = cell_centre(map, {5, 9});
  FrontierParams params;
  params.min_cluster_cells = 4;
  EXPECT_TRUE(next_frontier_goal(map, robot, params).goal_m->isApprox(cell_centre(map, {9, 9})));
  params.min_cluster_cells = 5;
  EXPECT_TRUE(next_frontier_goal(map, robot, params).goal_m->isApprox(cell_centre(map, {29, 9})));
  params.min_cluster_cells = 4;
  params.min_goal_distance_m = 0.7;  // the speck's frontier is 0.4 to 0.6 away
  EXPECT_TRUE(next_frontier_goal(map, robot, params).goal_m->isApprox(cell_centre(map, {29, 9})));
}

TEST(Frontier, NoGoalWhenAllIsSeen) {
  GridMap map = seen_grid(40, 20);
  EXPECT_FALSE(next_frontier_goal(map, cell_centre(map, {5, 9}), {}).goal_m);
  block(map, 20, 25, 0, 19);  // unseen but blocked cells are not worth a visit
  for (int r = 0; r < 20; ++r) map.seen[cell_index(map, {22, r})] = 0;
  EXPECT_FALSE(next_frontier_goal(map, cell_centre(map, {5, 9}), {}).goal_m);
  GridMap nothing_seen = make_grid(map.spec);  // no seen cell, so no frontier
  EXPECT_FALSE(next_frontier_goal(nothing_seen, {1.0, 1.0}, {}).goal_m);
  EXPECT_FALSE(next_frontier_goal(map, {-1.0, 1.0}, {}).goal_m);  // outside the grid
}

TEST(Frontier, EqualDistancesGoToTheLowerCellIndex) {
  GridMap map = seen_grid(21, 21);
  unsee(map, 0, 20, 0, 0);    // south row unseen
  unsee(map, 0, 20, 20, 20);  // north row unseen: both frontiers 9 rows from the centre
  const GoalResult goal = next_frontier_goal(map, cell_centre(map, {10, 10}), {});
  ASSERT_TRUE(goal.goal_m);
  EXPECT_TRUE(goal.goal_m->isApprox(cell_centre(map, {10, 1})));
}

}  // namespace
}  // namespace mite::explore
