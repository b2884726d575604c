#pragma once
// The arena on the ground plane (world x, y) as a row-major grid of square cells: what the robot
// knows is blocked (a prior map of walls and obstacles, or cells where it bumped into something)
// and what its camera has covered. Plain data, so a test, the mission and a report read the same
// cells. A cell is addressed by (column, row) = (x index, y index); its index is row * cols + col,
// and that index breaks every tie in explore/ so results never depend on container order.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

#include "sim/op_counts.hpp"
#include "sim/problems.hpp"

namespace mite::explore {

// Grids past this many cells are refused: a typo in cell_m (0.0001) must not allocate gigabytes.
inline constexpr long long kMaxGridCells = 4'000'000;

struct GridSpec {
  Eigen::Vector2d min_m{0, 0}, max_m{1, 1};  // the arena's corners in world metres
  double cell_m = 0.1;                       // cell side
  // Problems naming the field ("cell_m", "min_m/0", ...); empty when valid. The grid's cell count
  // (ceil of each extent over cell_m) must be at most kMaxGridCells.
  sim::Problems validate() const;
};

enum class Cell : std::uint8_t { unknown, free, blocked };

struct GridMap {
  GridSpec spec;
  int cols = 0, rows = 0;
  std::vector<Cell> cells;          // occupancy: unknown until seen free or known/bumped blocked
  std::vector<std::uint8_t> seen;   // 1 once the camera footprint covered the cell (coverage)
};

// cols = ceil((max - min) / cell_m) per axis (a last partial cell is whole), every cell unknown
// and unseen. std::invalid_argument naming the problems when the spec is invalid.
GridMap make_grid(const GridSpec&);

// The cell containing the point; points on the max edge belong to the last cell. None outside.
std::optional<Eigen::Vector2i> cell_of(const GridMap&, const Eigen::Vector2d& point_m);
Eigen::Vector2d cell_centre(const GridMap&, const Eigen::Vector2i& cell);
inline bool in_grid(const GridMap& map, const Eigen::Vector2i& cell) {
  return cell.x() >= 0 && cell.y() >= 0 && cell.x() < map.cols && cell.y() < map.rows;
}
inline int cell_index(const GridMap& map, const Eigen::Vector2i& cell) { return cell.y() * map.cols + cell.x(); }
inline Eigen::Vector2i cell_at(const GridMap& map, int index) { return {index % map.cols, index / map.cols}; }

// An obstacle's outline on the ground: a box (half sizes along its own axes, turned by yaw about
// world z) or a circle (a cylinder standing on the ground).
struct Footprint {
  enum class Kind { box, circle } kind = Kind::box;
  Eigen::Vector2d centre_m{0, 0};
  Eigen::Vector2d half_size_m{0, 0};
  double yaw_rad = 0;
  double radius_m = 0;
};

// Map "known": blocks every cell whose inscribed disc (radius cell_m / 2) overlaps the obstacle
// grown by inflate_m, i.e. distance(cell centre, outline) < inflate_m + cell_m / 2, plus the cell
// holding the obstacle's centre (an obstacle smaller than a cell still blocks one). The half cell
// is why a wall thinner than a cell leaves no gap. Blocked cells stay blocked.
// Counting rule, per cell tested (the obstacle's grown bounding box): 4 fp32 MACs (rotation into
// the box frame) + 4 element-wise ops (offsets, clamps, norm) for a box, 2 MACs + 2 element-wise
// for a circle, and 1 comparison (the distance test).
sim::OpCounts mark_known_obstacles(GridMap&, const std::vector<Footprint>&, double inflate_m);

// A bump at point_m: blocks the cells whose centre lies within radius_m of it, and the cell
// holding the point. Counting rule, per cell tested (the disc's bounding box): 2 fp32 MACs (the
// squared distance) + 2 element-wise ops (the offsets) + 1 comparison.
sim::OpCounts mark_blocked(GridMap&, const Eigen::Vector2d& point_m, double radius_m);

// Seen cells / cells not blocked, both counted over cells not blocked (so a bumped cell leaves
// numerator and denominator alike); 0 for a grid with no free cell. A reporting figure, uncounted.
double coverage_fraction(const GridMap&);

}  // namespace mite::explore
