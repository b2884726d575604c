#include "autonomy/explore/planner.hpp"

#include "autonomy/explore/grid_search.hpp"

namespace mite::explore {

PlanResult plan_path(const GridMap& map, const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m,
                     const PlannerParams& params) {
  PlanResult result;
  const auto from = cell_of(map, from_m), to = cell_of(map, to_m);
  result.ops.comparisons += 2;
  if (!from || !to) return result;
  const int start = cell_index(map, *from), goal = cell_index(map, *to);
  ++result.ops.comparisons;
  if (map.cells[goal] == Cell::blocked) return result;
  detail::SearchScratch& scratch = detail::scratch_for(map);
  detail::build_passable(map, params.clearance_m, start, goal, scratch, result.ops);
  const detail::SearchOutcome outcome =
      detail::search(map, start, goal, nullptr, params.max_expansions, scratch, result.ops);
  if (outcome.reached < 0) return result;
  result.path = detail::extract_path(map, outcome.reached, from_m, to_m, scratch, result.ops);
  return result;
}

}  // namespace mite::explore
