#include "autonomy/explore/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mite::explore {
namespace {

GridMap open_grid() {  // 60 x 40 cells of 0.1 m
  GridSpec spec;
  spec.max_m = {6.0, 4.0};
  return make_grid(spec);
}

void block(GridMap& map, int col, int row) { map.cells[cell_index(map, {col, row})] = Cell::blocked; }

// The optimal 8-connected cost by plain relaxation to a fixed point: an oracle that shares no
// code with the planner (same rules: blocked impassable, no corner cutting).
double oracle_cost(const GridMap& map, const Eigen::Vector2i& from, const Eigen::Vector2i& to) {
  std::vector<double> cost(map.cells.size(), 1e300);
  cost[cell_index(map, from)] = 0;
  const auto open = [&](int c, int r) {
    return c >= 0 && r >= 0 && c < map.cols && r < map.rows && map.cells[r * map.cols + c] != Cell::blocked;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (int r = 0; r < map.rows; ++r)
      for (int c = 0; c < map.cols; ++c)
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            if ((dr == 0 && dc == 0) || !open(c + dc, r + dr) || !open(c, r)) continue;
            if (dr != 0 && dc != 0 && (!open(c + dc, r) || !open(c, r + dr))) continue;
            const double step = (dr != 0 && dc != 0 ? std::numbers::sqrt2 : 1.0) * map.spec.cell_m;
            double& next = cost[(r + dr) * map.cols + c + dc];
            if (cost[r * map.cols + c] + step < next - 1e-12) {
              next = cost[r * map.cols + c] + step;
              changed = true;
            }
          }
  }
  return cost[cell_index(map, to)];
}

// Every segment of the path, sampled finely, lies on cells that are not blocked.
bool path_is_clear(const GridMap& map, const Path& path) {
  for (std::size_t i = 1; i < path.waypoints_m.size(); ++i) {
    for (int k = 0; k <= 400; ++k) {
      const Eigen::Vector2d p = path.waypoints_m[i - 1] + (path.waypoints_m[i] - path.waypoints_m[i - 1]) * (k / 400.0);
      const auto cell = cell_of(map, p);
      if (!cell || map.cells[cell_index(map, *cell)] == Cell::blocked) return false;
    }
  }
  return true;
}

TEST(Planner, OpenGridIsOctileOptimalAndStraight) {
  const GridMap map = open_grid();
  const Eigen::Vector2d from = cell_centre(map, {2, 3}), to = cell_centre(map, {50, 20});
  const PlanResult plan = plan_path(map, from, to, {});
  ASSERT_TRUE(plan.path.found);
  EXPECT_NEAR(plan.path.grid_cost_m, 0.1 * (31 + 17 * std::numbers::sqrt2), 1e-9);
  ASSERT_EQ(plan.path.waypoints_m.size(), 2u);  // line of sight: one straight segment
  EXPECT_EQ(plan.path.waypoints_m.front(), from);
  EXPECT_EQ(plan.path.waypoints_m.back(), to);
  EXPECT_NEAR(plan.path.length_m, (to - from).norm(), 1e-12);
  EXPECT_GT(plan.ops.comparisons, 0);
  EXPECT_GT(plan.ops.elementwise_ops, 0);
}

TEST(Planner, SameCellIsAZeroLengthPath) {
  const GridMap map = open_grid();
  const PlanResult plan = plan_path(map, {1.01, 1.01}, {1.08, 1.02}, {});
  ASSERT_TRUE(plan.path.found);
  EXPECT_EQ(plan.path.grid_cost_m, 0.0);
  EXPECT_EQ(plan.path.waypoints_m.size(), 2u);
}

TEST(Planner, GoesAroundAWallOptimallyWithFewCorners) {
  GridMap map = open_grid();
  for (int row = 0; row < 35; ++row) block(map, 30, row);  // a wall with a gap at rows 35..39
  const Eigen::Vector2d from = cell_centre(map, {10, 10}), to = cell_centre(map, {50, 10});
  const PlanResult plan = plan_path(map, from, to, {});
  ASSERT_TRUE(plan.path.found);
  EXPECT_NEAR(plan.path.grid_cost_m, oracle_cost(map, {10, 10}, {50, 10}), 1e-9);
  EXPECT_GT(plan.path.grid_cost_m, 2 * std::hypot(2.0, 2.45));  // at least straight to the gap and back
  EXPECT_TRUE(path_is_clear(map, plan.path));
  EXPECT_LE(plan.path.waypoints_m.size(), 5u);  // from, the corners at the gap, to
  EXPECT_GE(plan.path.waypoints_m.size(), 3u);
  EXPECT_LE(plan.path.length_m, plan.path.grid_cost_m + 1e-12);
  // Simplified: no waypoint could be dropped (its neighbours are not in line of sight).
  for (std::size_t i = 1; i + 1 < plan.path.waypoints_m.size(); ++i) {
    Path shortcut;
    shortcut.waypoints_m = {plan.path.waypoints_m[i - 1], plan.path.waypoints_m[i + 1]};
    EXPECT_FALSE(path_is_clear(map, shortcut)) << i;
  }
}

TEST(Planner, NoDiagonalSlipThroughADiagonalWall) {
  GridMap map = open_grid();
  for (int i = 0; i < 40; ++i) block(map, 10 + i, i);  // cells touching only at corners
  const PlanResult plan = plan_path(map, cell_centre(map, {30, 5}), cell_centre(map, {5, 30}), {});
  EXPECT_FALSE(plan.path.found);
}

TEST(Planner, EnclosedOrBlockedGoalIsNotFound) {
  GridMap map = open_grid();
  for (int c = 39; c <= 41; ++c)
    for (int r = 19; r <= 21; ++r)
      if (c != 40 || r != 20) block(map, c, r);
  EXPECT_FALSE(plan_path(map, cell_centre(map, {5, 5}), cell_centre(map, {40, 20}), {}).path.found);
  EXPECT_FALSE(plan_path(map, cell_centre(map, {5, 5}), cell_centre(map, {39, 20}), {}).path.found);  // blocked
  EXPECT_FALSE(plan_path(map, {-0.5, 1.0}, cell_centre(map, {5, 5}), {}).path.found);                // outside
  EXPECT_FALSE(plan_path(map, cell_centre(map, {5, 5}), {1.0, 4.5}, {}).path.found);
  // From inside the ring to itself is fine; a robot standing on a blocked cell may still leave.
  EXPECT_TRUE(plan_path(map, cell_centre(map, {39, 20}), cell_centre(map, {5, 5}), {}).path.found);
}

TEST(Planner, RespectsMaxExpansions) {
  const GridMap map = open_grid();
  const Eigen::Vector2d from = cell_centre(map, {0, 0}), to = cell_centre(map, {20, 0});
  PlannerParams params;
  params.max_expansions = 21;  // A* along the row expands exactly its 21 cells
  EXPECT_TRUE(plan_path(map, from, to, params).path.found);
  params.max_expansions = 20;
  const PlanResult cut = plan_path(map, from, to, params);
  EXPECT_FALSE(cut.path.found);
  EXPECT_GT(cut.ops.comparisons, 0);
}

TEST(Planner, ClearanceClosesANarrowGapButLetsTheStartLeaveAWall) {
  GridMap map = open_grid();
  for (int row = 0; row < 40; ++row)
    if (row != 20) block(map, 30, row);  // a one-cell gap
  const Eigen::Vector2d from = cell_centre(map, {10, 20}), to = cell_centre(map, {50, 20});
  EXPECT_TRUE(plan_path(map, from, to, {}).path.found);
  PlannerParams params;
  params.clearance_m = 0.1;  // the gap's cell is 0.1 from the wall cells beside it
  EXPECT_FALSE(plan_path(map, from, to, params).path.found);
  // Beside the wall (within clearance) the robot may still leave it and reach a goal beside it.
  EXPECT_TRUE(plan_path(map, cell_centre(map, {29, 5}), cell_centre(map, {29, 30}), params).path.found);
}

TEST(Planner, ARobotOnAnIsolatedBumpCanLeaveItsClearance) {
  GridMap map = open_grid();
  block(map, 20, 20);  // the bump it stands on, nothing else near
  PlannerParams params;
  params.clearance_m = 0.2;
  EXPECT_TRUE(plan_path(map, cell_centre(map, {20, 20}), cell_centre(map, {40, 20}), params).path.found);
}

TEST(Planner, ClearanceKeepsThePathAwayFromAnObstacle) {
  GridMap map = open_grid();
  block(map, 30, 20);
  PlannerParams params;
  params.clearance_m = 0.3;
  const PlanResult plan = plan_path(map, cell_centre(map, {10, 20}), cell_centre(map, {50, 20}), params);
  ASSERT_TRUE(plan.path.found);
  const Eigen::Vector2d obstacle = cell_centre(map, {30, 20});
  for (std::size_t i = 1; i < plan.path.waypoints_m.size(); ++i) {
    const Eigen::Vector2d a = plan.path.waypoints_m[i - 1], b = plan.path.waypoints_m[i];
    const double t = std::clamp((obstacle - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    EXPECT_GT((a + t * (b - a) - obstacle).norm(), 0.3 - 0.5 * 0.1) << i;  // within half a cell
  }
}

TEST(Planner, CountsFollowTheRule) {
  GridSpec spec;
  spec.max_m = {0.3, 0.1};  // three cells in a row, planned from the first to the last
  const GridMap map = make_grid(spec);
  const PlanResult plan = plan_path(map, cell_centre(map, {0, 0}), cell_centre(map, {2, 0}), {});
  ASSERT_TRUE(plan.path.found);
  // Comparisons: 3 end points + 3 passability + 3 pops x 2 + 2 expanded cells x 8 neighbours x 2
  // + 3 neighbours reached x 2 (closed, improvement) + line of sight 2 + 3 + 3 cells walked; no
  // sift steps (the heap never holds two entries). Element-wise: 3 heuristics x 4 + 2 pushes x 2.
  EXPECT_EQ(plan.ops.comparisons, 3 + 3 + 6 + 32 + 6 + 8);
  EXPECT_EQ(plan.ops.elementwise_ops, 12 + 4);
  EXPECT_EQ(plan.ops.total_macs(), 0);
}

TEST(Planner, SameMapSamePath) {
  GridMap map = open_grid();
  for (int row = 5; row < 35; ++row) block(map, 25, row);
  const auto a = plan_path(map, cell_centre(map, {10, 20}), cell_centre(map, {40, 20}), {});
  const auto b = plan_path(map, cell_centre(map, {10, 20}), cell_centre(map, {40, 20}), {});
  EXPECT_EQ(a.path.waypoints_m, b.path.waypoints_m);
  EXPECT_EQ(a.ops, b.ops);
}

}  // namespace
}  // namespace mite::explore
