#pragma once
// Grid A* (8-connected, octile heuristic) over a GridMap: blocked cells are impassable, unknown
// cells passable (the optimistic assumption that makes exploration go into the unknown), and a
// diagonal step never cuts the corner of a blocked cell (so a diagonal wall has no gaps).
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "autonomy/explore/grid_map.hpp"

namespace mite::explore {

struct PlannerParams {
  // Cells whose centre lies within clearance_m of a blocked cell's centre are impassable too,
  // except those connected (through such cells) to the start or the goal cell: a robot that is
  // already near a wall may leave it, and a goal near one may be reached.
  double clearance_m = 0.0;
  std::int64_t max_expansions = 200000;  // cells expanded before giving up (not found)
};

struct Path {
  bool found = false;
  // from_m, then the corners of the line-of-sight simplified cell path (cell centres), then to_m.
  // Each segment crosses passable cells only.
  std::vector<Eigen::Vector2d> waypoints_m;
  double length_m = 0;     // the polyline length of waypoints_m: what the robot drives
  double grid_cost_m = 0;  // the optimal 8-connected cell path's length (octile), before simplifying
};

struct PlanResult { Path path; sim::OpCounts ops; };

// The shortest 8-connected path from from_m's cell to to_m's cell. Not found when either point is
// outside the grid, the goal cell is blocked, no path exists, or max_expansions is reached first.
// The start cell is always allowed (a robot standing on a bumped cell can leave it). Ties in the
// open list are broken by cell index, so the same map always gives the same path.
// Counting rule: 1 comparison per heap sift step (push and pop), per neighbour test (passability,
// corner cut, closed, cost improvement: 1 each) and per cell walked in simplification; per
// neighbour pushed 2 element-wise ops (g + step cost, f = g + h) + 4 for the octile heuristic;
// per cell tested when growing the clearance, 2 fp32 MACs + 1 comparison.
PlanResult plan_path(const GridMap&, const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m, const PlannerParams&);

}  // namespace mite::explore
