#pragma once
// The search machinery plan_path and next_frontier_goal share (internal to explore/): the cells a
// segment crosses, which cells a search may enter, a best-first search over 8-connected cells
// with a counted binary heap, and turning its cell path into simplified waypoints.
#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "autonomy/explore/planner.hpp"

namespace mite::explore::detail {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Per-thread buffers sized to the grid, reused by every call: a plan at camera rate allocates
// nothing once the first one has run.
struct SearchScratch {
  struct Entry { double f; int cell; };
  std::vector<double> g;
  std::vector<int> parent;
  std::vector<std::uint8_t> closed;
  std::vector<std::uint8_t> passable;  // 1: a search may enter the cell
  std::vector<Entry> heap;
  std::vector<int> stack;              // flood fills
  std::vector<int> cell_path;          // start .. reached
  std::vector<std::uint8_t> frontier;  // next_frontier_goal's marks
  std::vector<int> cluster;            // frontier cluster label per cell, -1 none
  std::vector<int> cluster_size;
};
SearchScratch& scratch_for(const GridMap& map);

// Calls visit(cell) for each cell (in or out of the grid) that the segment a_m -> b_m passes
// through, in order, from a_m's cell to b_m's; where it passes exactly through a corner, both
// cells beside the corner too. Stops and returns false as soon as visit returns false.
template <class Visit>
bool walk_segment(const GridMap& map, const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, Visit&& visit) {
  const Eigen::Vector2d a = (a_m - map.spec.min_m) / map.spec.cell_m, b = (b_m - map.spec.min_m) / map.spec.cell_m;
  Eigen::Vector2i cell{static_cast<int>(std::floor(a.x())), static_cast<int>(std::floor(a.y()))};
  const Eigen::Vector2i last{static_cast<int>(std::floor(b.x())), static_cast<int>(std::floor(b.y()))};
  const Eigen::Vector2d d = b - a;
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  const auto first_crossing = [](double p, double dp, int c, int s) {
    if (dp == 0) return kInfinity;
    return ((s > 0 ? c + 1.0 : static_cast<double>(c)) - p) / dp;
  };
  double t_x = first_crossing(a.x(), d.x(), cell.x(), step_x), t_y = first_crossing(a.y(), d.y(), cell.y(), step_y);
  const double dt_x = d.x() == 0 ? kInfinity : 1.0 / std::abs(d.x()), dt_y = d.y() == 0 ? kInfinity : 1.0 / std::abs(d.y());
  if (!visit(cell)) return false;
  for (int steps = std::abs(last.x() - cell.x()) + std::abs(last.y() - cell.y()); steps > 0 && cell != last; --steps) {
    if (t_x == t_y) {  // through a corner: both side cells, then the diagonal one
      if (!visit(Eigen::Vector2i(cell.x() + step_x, cell.y())) || !visit(Eigen::Vector2i(cell.x(), cell.y() + step_y)))
        return false;
      cell += Eigen::Vector2i(step_x, step_y);
      t_x += dt_x;
      t_y += dt_y;
      --steps;
    } else if (t_x < t_y) {
      cell.x() += step_x;
      t_x += dt_x;
    } else {
      cell.y() += step_y;
      t_y += dt_y;
    }
    if (!visit(cell)) return false;
  }
  return true;
}

// Fills scratch.passable: not blocked, and outside the clearance of blocked cells unless joined
// (through cells inside it) to `start` or `goal` (-1: none). `start` is always passable.
void build_passable(const GridMap& map, double clearance_m, int start, int goal, SearchScratch& scratch,
                    sim::OpCounts& ops);

// Best-first search from `start` over passable cells (8-connected, no corner cutting): A* towards
// `target` with the octile heuristic, or Dijkstra to the nearest cell marked in `goals` when
// target is -1. Returns the goal cell closed first (-1: none within max_expansions); scratch.g and
// scratch.parent hold the tree. Ties in the open list go to the lower cell index.
struct SearchOutcome { int reached = -1; std::int64_t expansions = 0; };
SearchOutcome search(const GridMap& map, int start, int target, const std::vector<std::uint8_t>* goals,
                     std::int64_t max_expansions, SearchScratch& scratch, sim::OpCounts& ops);

// The path from the search tree to `reached`: from_m, the corners kept by line-of-sight
// simplification over passable cells, to_m; lengths filled.
Path extract_path(const GridMap& map, int reached, const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m,
                  SearchScratch& scratch, sim::OpCounts& ops);

}  // namespace mite::explore::detail
