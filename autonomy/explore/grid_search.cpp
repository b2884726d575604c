#include "autonomy/explore/grid_search.hpp"

#include <algorithm>
#include <array>
#include <numbers>

namespace mite::explore::detail {
namespace {

const std::array<Eigen::Vector2i, 8> kSteps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}}};

bool before(const SearchScratch::Entry& a, const SearchScratch::Entry& b) {
  return a.f < b.f || (a.f == b.f && a.cell < b.cell);
}

// A binary min-heap on (f, cell) whose sift steps are counted: std::push_heap hides them.
void heap_push(std::vector<SearchScratch::Entry>& heap, SearchScratch::Entry entry, sim::OpCounts& ops) {
  std::size_t i = heap.size();
  heap.push_back(entry);
  while (i > 0) {
    const std::size_t up = (i - 1) / 2;
    ++ops.comparisons;
    if (!before(heap[i], heap[up])) break;
    std::swap(heap[i], heap[up]);
    i = up;
  }
}

SearchScratch::Entry heap_pop(std::vector<SearchScratch::Entry>& heap, sim::OpCounts& ops) {
  const SearchScratch::Entry top = heap.front();
  heap.front() = heap.back();
  heap.pop_back();
  for (std::size_t i = 0;;) {
    std::size_t best = i;
    for (const std::size_t child : {2 * i + 1, 2 * i + 2}) {
      if (child >= heap.size()) break;
      ++ops.comparisons;
      if (before(heap[child], heap[best])) best = child;
    }
    if (best == i) break;
    std::swap(heap[i], heap[best]);
    i = best;
  }
  return top;
}

// Octile distance in metres between two cells: the exact 8-connected length on an open grid.
double octile(const GridMap& map, int a, int b) {
  const int dx = std::abs(a % map.cols - b % map.cols), dy = std::abs(a / map.cols - b / map.cols);
  const int lo = std::min(dx, dy), hi = std::max(dx, dy);
  return map.spec.cell_m * ((hi - lo) + std::numbers::sqrt2 * lo);
}

// Marks passable the not-blocked cells inside the clearance that are 8-connected to `seed`
// through such cells: the clearance region the seed stands in (a seed on a blocked cell, a robot
// on a bump, stands in the region around it).
void open_region(const GridMap& map, int seed, const std::vector<std::uint8_t>& near, SearchScratch& scratch,
                 sim::OpCounts& ops) {
  if (seed < 0 || !(near[seed] || map.cells[seed] == Cell::blocked)) return;
  scratch.stack.assign(1, seed);
  scratch.passable[seed] = 1;
  while (!scratch.stack.empty()) {
    const Eigen::Vector2i cell = cell_at(map, scratch.stack.back());
    scratch.stack.pop_back();
    for (const Eigen::Vector2i& step : kSteps) {
      const Eigen::Vector2i next = cell + step;
      ++ops.comparisons;
      if (!in_grid(map, next)) continue;
      const int index = cell_index(map, next);
      if (scratch.passable[index] || !near[index] || map.cells[index] == Cell::blocked) continue;
      scratch.passable[index] = 1;
      scratch.stack.push_back(index);
    }
  }
}

}  // namespace

SearchScratch& scratch_for(const GridMap& map) {
  thread_local SearchScratch scratch;
  const std::size_t count = map.cells.size();
  scratch.g.resize(count);
  scratch.parent.resize(count);
  scratch.closed.resize(count);
  scratch.passable.resize(count);
  return scratch;
}

void build_passable(const GridMap& map, double clearance_m, int start, int goal, SearchScratch& scratch,
                    sim::OpCounts& ops) {
  const std::size_t count = map.cells.size();
  for (std::size_t i = 0; i < count; ++i) scratch.passable[i] = map.cells[i] != Cell::blocked;
  ops.comparisons += static_cast<std::int64_t>(count);
  const int reach = static_cast<int>(std::floor(clearance_m / map.spec.cell_m));
  if (reach >= 1) {
    // The disc of cell offsets within clearance_m, computed once per call.
    thread_local std::vector<Eigen::Vector2i> offsets;
    offsets.clear();
    const double limit = (clearance_m / map.spec.cell_m) * (clearance_m / map.spec.cell_m);
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx)
        if (dx * dx + dy * dy <= limit && (dx != 0 || dy != 0)) offsets.emplace_back(dx, dy);
    ops.macs_fp32 += 2 * static_cast<std::int64_t>((2 * reach + 1) * (2 * reach + 1));
    ops.comparisons += static_cast<std::int64_t>((2 * reach + 1) * (2 * reach + 1));
    thread_local std::vector<std::uint8_t> near;
    near.assign(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
      if (map.cells[i] != Cell::blocked) continue;
      const Eigen::Vector2i cell = cell_at(map, static_cast<int>(i));
      for (const Eigen::Vector2i& offset : offsets) {
        const Eigen::Vector2i other = cell + offset;
        ++ops.comparisons;
        if (in_grid(map, other)) near[cell_index(map, other)] = 1;
      }
    }
    for (std::size_t i = 0; i < count; ++i)
      if (near[i]) scratch.passable[i] = 0;
    open_region(map, start, near, scratch, ops);
    open_region(map, goal, near, scratch, ops);
  }
  scratch.passable[start] = 1;
}

SearchOutcome search(const GridMap& map, int start, int target, const std::vector<std::uint8_t>* goals,
                     std::int64_t max_expansions, SearchScratch& scratch, sim::OpCounts& ops) {
  std::fill(scratch.g.begin(), scratch.g.end(), kInfinity);
  std::fill(scratch.closed.begin(), scratch.closed.end(), std::uint8_t{0});
  scratch.heap.clear();
  const auto heuristic = [&](int cell) {
    if (target < 0) return 0.0;
    ops.elementwise_ops += 4;  // two differences, min/max, the weighted sum
    return octile(map, cell, target);
  };
  scratch.g[start] = 0;
  scratch.parent[start] = -1;
  heap_push(scratch.heap, {heuristic(start), start}, ops);
  SearchOutcome outcome;
  const double diagonal = std::numbers::sqrt2 * map.spec.cell_m;
  while (!scratch.heap.empty()) {
    const int cell = heap_pop(scratch.heap, ops).cell;
    ++ops.comparisons;
    if (scratch.closed[cell]) continue;  // a stale entry: the cell was closed at a lower cost
    if (outcome.expansions >= max_expansions) break;
    scratch.closed[cell] = 1;
    ++outcome.expansions;
    ++ops.comparisons;
    if (goals ? (*goals)[cell] != 0 : cell == target) {
      outcome.reached = cell;
      return outcome;
    }
    const Eigen::Vector2i here = cell_at(map, cell);
    for (const Eigen::Vector2i& step : kSteps) {
      const Eigen::Vector2i next = here + step;
      ops.comparisons += 2;  // in the grid, passable
      if (!in_grid(map, next) || !scratch.passable[cell_index(map, next)]) continue;
      const bool diagonal_step = step.x() != 0 && step.y() != 0;
      if (diagonal_step) {
        ++ops.comparisons;  // the corner cut
        if (!scratch.passable[cell_index(map, {next.x(), here.y()})] || !scratch.passable[cell_index(map, {here.x(), next.y()})])
          continue;
      }
      const int index = cell_index(map, next);
      ops.comparisons += 2;  // closed, improvement
      if (scratch.closed[index]) continue;
      const double g = scratch.g[cell] + (diagonal_step ? diagonal : map.spec.cell_m);
      if (!(g < scratch.g[index])) continue;
      scratch.g[index] = g;
      scratch.parent[index] = cell;
      ops.elementwise_ops += 2;
      heap_push(scratch.heap, {g + heuristic(index), index}, ops);
    }
  }
  return outcome;
}

Path extract_path(const GridMap& map, int reached, const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m,
                  SearchScratch& scratch, sim::OpCounts& ops) {
  Path path;
  path.found = true;
  path.grid_cost_m = scratch.g[reached];
  scratch.cell_path.clear();
  for (int cell = reached; cell >= 0; cell = scratch.parent[cell]) scratch.cell_path.push_back(cell);
  std::reverse(scratch.cell_path.begin(), scratch.cell_path.end());
  const auto clear = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return walk_segment(map, a, b, [&](const Eigen::Vector2i& cell) {
      ++ops.comparisons;
      return in_grid(map, cell) && scratch.passable[cell_index(map, cell)] != 0;
    });
  };
  // Candidates in order: every cell centre of the path, then to_m. String pulling: keep the
  // anchor while the next candidate is in line of sight; else the previous candidate is a corner.
  const std::size_t candidates = scratch.cell_path.size() + 1;
  const auto candidate = [&](std::size_t i) {
    return i + 1 < candidates ? cell_centre(map, cell_at(map, scratch.cell_path[i])) : to_m;
  };
  path.waypoints_m.push_back(from_m);
  Eigen::Vector2d anchor = from_m;
  for (std::size_t i = 1; i < candidates; ++i) {
    if (clear(anchor, candidate(i))) continue;
    anchor = candidate(i - 1);
    path.waypoints_m.push_back(anchor);
  }
  path.waypoints_m.push_back(to_m);
  for (std::size_t i = 1; i < path.waypoints_m.size(); ++i)
    path.length_m += (path.waypoints_m[i] - path.waypoints_m[i - 1]).norm();
  return path;
}

}  // namespace mite::explore::detail
