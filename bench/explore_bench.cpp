// Deciding where to go, at the sizes a mission runs them at camera rate: the example arena
// (4.2 m x 3.2 m, walls, a crate and a pillar) on 0.1 m and 0.05 m cells.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "autonomy/explore/coverage.hpp"
#include "autonomy/explore/frontier.hpp"
#include "autonomy/explore/planner.hpp"

namespace {

using namespace mite::explore;

// scenarios/examples/explore.json's obstacles, with an inner wall so paths must turn.
GridMap example_arena(double cell_m) {
  GridSpec spec;
  spec.min_m = {-1.1, -1.6};
  spec.max_m = {3.1, 1.6};
  spec.cell_m = cell_m;
  GridMap map = make_grid(spec);
  const auto box = [](double x, double y, double hx, double hy, double yaw = 0.0) {
    Footprint f;
    f.centre_m = {x, y};
    f.half_size_m = {hx, hy};
    f.yaw_rad = yaw;
    return f;
  };
  Footprint pillar;
  pillar.kind = Footprint::Kind::circle;
  pillar.centre_m = {2.2, -0.8};
  pillar.radius_m = 0.08;
  mark_known_obstacles(map,
                       {box(1.0, 1.6, 2.1, 0.05), box(1.0, -1.6, 2.1, 0.05), box(3.1, 0.0, 0.05, 1.6),
                        box(-1.1, 0.0, 0.05, 1.6), box(1.0, 0.0, 0.15, 0.15), box(0.3, -0.6, 0.05, 1.0, 0.3), pillar},
                       0.05);
  return map;
}

// A level camera 6 cm up, 128 x 128 pixels over 90 degrees (the example's), facing yaw.
Eigen::Isometry3d forward_camera(const Eigen::Vector2d& at, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0);
  pose.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  pose.linear().col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  pose.translation() = Eigen::Vector3d(at.x(), at.y(), 0.06);
  return pose;
}

GroundCamera example_camera() {
  GroundCamera camera;
  camera.width = camera.height = 128;
  camera.fx = camera.fy = 64;
  camera.cx = camera.cy = 63.5;
  camera.max_range_m = 2.0;
  return camera;
}

void BM_PlanPath(benchmark::State& state) {
  const GridMap map = example_arena(state.range(0) / 1000.0);
  PlannerParams params;
  params.clearance_m = 0.1;
  PlanResult plan;
  for (auto _ : state) {
    plan = plan_path(map, {-0.8, -1.3}, {2.8, 1.3}, params);
    benchmark::DoNotOptimize(plan.path.waypoints_m.data());
  }
  state.counters["cells"] = static_cast<double>(map.cells.size());
  state.counters["found"] = plan.path.found;
  state.counters["waypoints"] = static_cast<double>(plan.path.waypoints_m.size());
  state.counters["comparisons"] = static_cast<double>(plan.ops.comparisons);
}
BENCHMARK(BM_PlanPath)->Arg(100)->Arg(70)->Arg(50)->Unit(benchmark::kMicrosecond);  // cell size in mm; 70: 60 x 46

void BM_MarkSeen(benchmark::State& state) {
  const GridMap arena = example_arena(state.range(0) / 1000.0);
  GridMap map = arena;
  const GroundCamera camera = example_camera();
  const Eigen::Isometry3d pose = forward_camera({-0.5, -0.5}, 0.6);
  mite::sim::OpCounts ops;
  for (auto _ : state) {
    std::copy(arena.seen.begin(), arena.seen.end(), map.seen.begin());  // a fresh frame each time
    ops = mark_seen(map, pose, camera);
    benchmark::DoNotOptimize(map.seen.data());
  }
  state.counters["cells"] = static_cast<double>(map.cells.size());
  state.counters["MACs"] = static_cast<double>(ops.macs_fp32);
}
BENCHMARK(BM_MarkSeen)->Arg(100)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_NextFrontierGoal(benchmark::State& state) {
  GridMap map = example_arena(state.range(0) / 1000.0);
  const GroundCamera camera = example_camera();
  for (double yaw = 0; yaw < 6.2; yaw += 0.5) mark_seen(map, forward_camera({-0.5, -0.5}, yaw), camera);
  GoalResult goal;
  for (auto _ : state) {
    goal = next_frontier_goal(map, {-0.5, -0.5}, {});
    benchmark::DoNotOptimize(goal.path.waypoints_m.data());
  }
  state.counters["found"] = goal.goal_m.has_value();
  state.counters["coverage"] = coverage_fraction(map);
}
BENCHMARK(BM_NextFrontierGoal)->Arg(100)->Arg(50)->Unit(benchmark::kMicrosecond);

}  // namespace
