#pragma once
// The exploration policy: go to the nearest reachable frontier. Frontier-based exploration
// (Yamauchi 1997) because it is complete on a bounded grid (it ends only when every reachable
// cell is seen), needs nothing but the coverage map, and its choice is explainable on a map.
#include <Eigen/Core>

#include <optional>

#include "autonomy/explore/planner.hpp"

namespace mite::explore {

// A frontier cell is seen and not blocked, with a 4-neighbour in the grid that is unseen and not
// blocked. Frontier cells form clusters by 8-connectivity; clusters smaller than
// min_cluster_cells are ignored (single unseen specks are not worth a trip).
struct FrontierParams {
  int min_cluster_cells = 3;
  PlannerParams planner;            // passability and clearance as plan_path, expansion budget
  double min_goal_distance_m = 0.0; // frontier cells nearer than this (straight line) are skipped
};

struct GoalResult { std::optional<Eigen::Vector2d> goal_m; Path path; sim::OpCounts ops; };

// The frontier cell (of a large enough cluster) nearest to from_m by 8-connected path length
// (Dijkstra from from_m's cell; equal lengths go to the lower cell index), its centre as goal_m
// and the simplified path to it. No goal when there is no such frontier reachable: everything
// reachable is seen (or from_m is outside the grid).
// Counting rule: 1 comparison (start in the grid); 1 per grid cell and per 4-neighbour looked at for being a frontier,
// 1 per neighbour looked at when labelling clusters, 2 fp32 MACs + 2 comparisons per frontier
// cell (cluster size, distance), then the search and simplification by plan_path's rule (with no
// heuristic ops: Dijkstra).
GoalResult next_frontier_goal(const GridMap&, const Eigen::Vector2d& from_m, const FrontierParams&);

}  // namespace mite::explore
