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
// Counting rule (comparisons unless said): 3 for the end points (in grid, goal blocked); 1 per
// grid cell for passability; with a clearance of r cells, 2 fp32 MACs + 1 per offset of the
// (2r + 1)^2 square (the disc), 1 per blocked cell and disc offset, 1 per neighbour looked at in
// the start's and goal's clearance regions; 1 per heap sift step (push and pop); per pop 1 (stale
// entry) + 1 (goal); per neighbour 2 (in grid, passable) + 1 for a diagonal (corner cut) + 2
// (closed, cost improvement); per push 2 element-wise ops (g + step, f = g + h) + 4 for the
// octile heuristic; 1 per cell walked when simplifying.
PlanResult plan_path(const GridMap&, const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m, const PlannerParams&);

}  // namespace mite::explore
