#include "autonomy/explore/frontier.hpp"


#include "autonomy/explore/grid_search.hpp"

namespace mite::explore {
namespace {

bool open_unseen(const GridMap& map, const Eigen::Vector2i& cell) {
  if (!in_grid(map, cell)) return false;
  const int index = cell_index(map, cell);
  return map.seen[index] == 0 && map.cells[index] != Cell::blocked;
}

// scratch.frontier: 1 on frontier cells (seen, not blocked, a 4-neighbour unseen and not blocked).
void mark_frontier(const GridMap& map, detail::SearchScratch& scratch, sim::OpCounts& ops) {
  scratch.frontier.assign(map.cells.size(), 0);
  for (int index = 0; index < static_cast<int>(map.cells.size()); ++index) {
    ++ops.comparisons;
    if (map.seen[index] == 0 || map.cells[index] == Cell::blocked) continue;
    const Eigen::Vector2i cell = cell_at(map, index);
    for (const Eigen::Vector2i& step : {Eigen::Vector2i(1, 0), Eigen::Vector2i(-1, 0), Eigen::Vector2i(0, 1), Eigen::Vector2i(0, -1)}) {
      ++ops.comparisons;
      if (open_unseen(map, cell + step)) {
        scratch.frontier[index] = 1;
        break;
      }
    }
  }
}

// scratch.cluster: the 8-connected component of each frontier cell, labelled in index order;
// scratch.cluster_size: cells per label.
void label_clusters(const GridMap& map, detail::SearchScratch& scratch, sim::OpCounts& ops) {
  scratch.cluster.assign(map.cells.size(), -1);
  scratch.cluster_size.clear();
  for (int seed = 0; seed < static_cast<int>(map.cells.size()); ++seed) {
    if (!scratch.frontier[seed] || scratch.cluster[seed] >= 0) continue;
    const int label = static_cast<int>(scratch.cluster_size.size());
    scratch.cluster_size.push_back(1);
    scratch.cluster[seed] = label;
    scratch.stack.assign(1, seed);
    while (!scratch.stack.empty()) {
      const Eigen::Vector2i cell = cell_at(map, scratch.stack.back());
      scratch.stack.pop_back();
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector2i next = cell + Eigen::Vector2i(dx, dy);
          ++ops.comparisons;
          if (!in_grid(map, next)) continue;
          const int index = cell_index(map, next);
          if (!scratch.frontier[index] || scratch.cluster[index] >= 0) continue;
          scratch.cluster[index] = label;
          ++scratch.cluster_size[label];
          scratch.stack.push_back(index);
        }
      }
    }
  }
}

}  // namespace

GoalResult next_frontier_goal(const GridMap& map, const Eigen::Vector2d& from_m, const FrontierParams& params) {
  GoalResult result;
  const auto from = cell_of(map, from_m);
  ++result.ops.comparisons;
  if (!from) return result;
  detail::SearchScratch& scratch = detail::scratch_for(map);
  mark_frontier(map, scratch, result.ops);
  label_clusters(map, scratch, result.ops);
  // The goal marks: frontier cells of large enough clusters, far enough away.
  const double min_distance_sq = params.min_goal_distance_m * params.min_goal_distance_m;
  for (std::size_t i = 0; i < scratch.frontier.size(); ++i) {
    if (!scratch.frontier[i]) continue;
    const bool big = scratch.cluster_size[scratch.cluster[i]] >= params.min_cluster_cells;
    const bool far = (cell_centre(map, cell_at(map, static_cast<int>(i))) - from_m).squaredNorm() >= min_distance_sq;
    result.ops.comparisons += 2;
    result.ops.macs_fp32 += 2;
    scratch.frontier[i] = big && far;
  }
  const int start = cell_index(map, *from);
  detail::build_passable(map, params.planner.clearance_m, start, -1, scratch, result.ops);
  const detail::SearchOutcome outcome =
      detail::search(map, start, -1, &scratch.frontier, params.planner.max_expansions, scratch, result.ops);
  if (outcome.reached < 0) return result;
  result.goal_m = cell_centre(map, cell_at(map, outcome.reached));
  result.path = detail::extract_path(map, outcome.reached, from_m, *result.goal_m, scratch, result.ops);
  return result;
}

}  // namespace mite::explore
