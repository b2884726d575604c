#include "autonomy/explore/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

namespace mite::explore {
namespace {

// Cells along one axis; the tolerance keeps an extent that is a whole number of cells (4.2 / 0.1
// = 42.000000000000004) from gaining a sliver cell.
long long cells_along(double extent_m, double cell_m) {
  return std::max(1LL, static_cast<long long>(std::ceil(extent_m / cell_m - 1e-9)));
}

// The box of cells whose centres may lie within `reach_m` of `centre_m`, clamped to the grid.
struct CellRange { int col_lo, col_hi, row_lo, row_hi; };
CellRange cells_near(const GridMap& map, const Eigen::Vector2d& centre_m, const Eigen::Vector2d& reach_m) {
  const auto index = [&](double v, double lo, int n) {
    return std::clamp(static_cast<int>(std::floor((v - lo) / map.spec.cell_m)), 0, n - 1);
  };
  const Eigen::Vector2d lo = centre_m - reach_m, hi = centre_m + reach_m;
  return {index(lo.x(), map.spec.min_m.x(), map.cols), index(hi.x(), map.spec.min_m.x(), map.cols),
          index(lo.y(), map.spec.min_m.y(), map.rows), index(hi.y(), map.spec.min_m.y(), map.rows)};
}

void block_cell_of(GridMap& map, const Eigen::Vector2d& point_m) {
  if (const auto cell = cell_of(map, point_m)) map.cells[cell_index(map, *cell)] = Cell::blocked;
}

// Distance from `point` to the footprint's outline (0 inside), with its counts per the rule in
// grid_map.hpp.
double distance_to(const Footprint& shape, const Eigen::Vector2d& point, sim::OpCounts& ops) {
  const Eigen::Vector2d offset = point - shape.centre_m;
  if (shape.kind == Footprint::Kind::circle) {
    ops.macs_fp32 += 2;
    ops.elementwise_ops += 2;
    return std::max(0.0, offset.norm() - shape.radius_m);
  }
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-shape.yaw_rad) * offset;
  const Eigen::Vector2d outside = (local.cwiseAbs() - shape.half_size_m).cwiseMax(0.0);
  ops.macs_fp32 += 4;
  ops.elementwise_ops += 4;
  return outside.norm();
}

// Half extents of the footprint's axis-aligned bounding box.
Eigen::Vector2d bounding_half_size(const Footprint& shape) {
  if (shape.kind == Footprint::Kind::circle) return Eigen::Vector2d::Constant(shape.radius_m);
  const double c = std::abs(std::cos(shape.yaw_rad)), s = std::abs(std::sin(shape.yaw_rad));
  return {c * shape.half_size_m.x() + s * shape.half_size_m.y(), s * shape.half_size_m.x() + c * shape.half_size_m.y()};
}

}  // namespace

sim::Problems GridSpec::validate() const {
  sim::Problems problems;
  sim::require_positive(problems, "cell_m", cell_m);
  sim::require_ordered(problems, "min_m/0", min_m.x(), "max_m/0", max_m.x());
  sim::require_ordered(problems, "min_m/1", min_m.y(), "max_m/1", max_m.y());
  if (problems.empty()) {
    const double cols = std::ceil((max_m.x() - min_m.x()) / cell_m), rows = std::ceil((max_m.y() - min_m.y()) / cell_m);
    if (!(cols * rows <= static_cast<double>(kMaxGridCells)))
      problems.push_back("cell_m: expected at most " + std::to_string(kMaxGridCells) + " cells over the arena, got " +
                         sim::format_number(cols * rows) + " (cell_m " + sim::format_number(cell_m) + ")");
  }
  return problems;
}

GridMap make_grid(const GridSpec& spec) {
  sim::throw_if_any(spec.validate(), "grid");
  GridMap map;
  map.spec = spec;
  map.cols = static_cast<int>(cells_along(spec.max_m.x() - spec.min_m.x(), spec.cell_m));
  map.rows = static_cast<int>(cells_along(spec.max_m.y() - spec.min_m.y(), spec.cell_m));
  const auto count = static_cast<std::size_t>(map.cols) * static_cast<std::size_t>(map.rows);
  map.cells.assign(count, Cell::unknown);
  map.seen.assign(count, 0);
  return map;
}

std::optional<Eigen::Vector2i> cell_of(const GridMap& map, const Eigen::Vector2d& point_m) {
  const Eigen::Vector2d offset = (point_m - map.spec.min_m) / map.spec.cell_m;
  if (!(offset.x() >= 0 && offset.y() >= 0)) return std::nullopt;  // also refuses NaN
  if (!(point_m.x() <= map.spec.max_m.x() && point_m.y() <= map.spec.max_m.y())) return std::nullopt;
  const Eigen::Vector2i cell{std::min(static_cast<int>(offset.x()), map.cols - 1),
                             std::min(static_cast<int>(offset.y()), map.rows - 1)};
  return cell;
}

Eigen::Vector2d cell_centre(const GridMap& map, const Eigen::Vector2i& cell) {
  return map.spec.min_m + (cell.cast<double>() + Eigen::Vector2d::Constant(0.5)) * map.spec.cell_m;
}

sim::OpCounts mark_known_obstacles(GridMap& map, const std::vector<Footprint>& obstacles, double inflate_m) {
  sim::OpCounts ops;
  const double reach = std::max(0.0, inflate_m) + 0.5 * map.spec.cell_m;
  for (const Footprint& shape : obstacles) {
    block_cell_of(map, shape.centre_m);
    const CellRange range = cells_near(map, shape.centre_m, bounding_half_size(shape) + Eigen::Vector2d::Constant(reach));
    for (int row = range.row_lo; row <= range.row_hi; ++row) {
      for (int col = range.col_lo; col <= range.col_hi; ++col) {
        const bool touches = distance_to(shape, cell_centre(map, {col, row}), ops) < reach;
        ++ops.comparisons;
        if (touches) map.cells[cell_index(map, {col, row})] = Cell::blocked;
      }
    }
  }
  return ops;
}

sim::OpCounts mark_blocked(GridMap& map, const Eigen::Vector2d& point_m, double radius_m) {
  sim::OpCounts ops;
  block_cell_of(map, point_m);
  const double radius = std::max(0.0, radius_m);
  const CellRange range = cells_near(map, point_m, Eigen::Vector2d::Constant(radius));
  for (int row = range.row_lo; row <= range.row_hi; ++row) {
    for (int col = range.col_lo; col <= range.col_hi; ++col) {
      const bool inside = (cell_centre(map, {col, row}) - point_m).squaredNorm() <= radius * radius;
      ops.macs_fp32 += 2;
      ops.elementwise_ops += 2;
      ++ops.comparisons;
      if (inside) map.cells[cell_index(map, {col, row})] = Cell::blocked;
    }
  }
  return ops;
}

double coverage_fraction(const GridMap& map) {
  std::int64_t open = 0, covered = 0;
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    if (map.cells[i] == Cell::blocked) continue;
    ++open;
    covered += map.seen[i] != 0;
  }
  return open == 0 ? 0.0 : static_cast<double>(covered) / static_cast<double>(open);
}

}  // namespace mite::explore
