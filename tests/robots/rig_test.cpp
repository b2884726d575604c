#include "robots/rig.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mite::robots {
namespace {

WaypointPath square_turn() {
  WaypointPath path;
  path.waypoints = {
      {0, Eigen::Vector3d(0.0, 0.0, 0.5), 0.0, 0.0, 0.0},
      {sim::kSecond, Eigen::Vector3d(1.0, 0.0, 0.5), 0.5, 0.0, 0.0},
      {3 * sim::kSecond, Eigen::Vector3d(1.0, 1.0, 0.7), 1.5, 0.2, 0.0},
      {4 * sim::kSecond, Eigen::Vector3d(0.0, 1.0, 0.5), 3.0, 0.0, 0.1},
  };
  return path;
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

TEST(WaypointPath, PassesThroughEveryWaypoint) {
  const WaypointPath path = square_turn();
  for (const Waypoint& w : path.waypoints) {
    const PathSample s = path_at(path, w.time);
    EXPECT_LT((s.position_m - w.position_m).norm(), 1e-12);
    const Eigen::Quaterniond q = Eigen::AngleAxisd(w.yaw_rad, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(w.pitch_rad, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(w.roll_rad, Eigen::Vector3d::UnitX());
    EXPECT_LT(angle_between(s.orientation, q), 1e-12);
  }
}

TEST(WaypointPath, StartsAndStopsAtRestAndHoldsOutside) {
  const WaypointPath path = square_turn();
  EXPECT_EQ(path_at(path, 0).velocity_m_s.norm(), 0.0);
  EXPECT_EQ(path_at(path, 4 * sim::kSecond).velocity_m_s.norm(), 0.0);
  EXPECT_GT(path_at(path, 1).acceleration_m_s2.norm(), 0.1);  // a spline starts from rest by accelerating
  const PathSample after = path_at(path, 10 * sim::kSecond);
  EXPECT_EQ(after.position_m, path.waypoints.back().position_m);
  EXPECT_EQ(after.angular_velocity_rad_s.norm(), 0.0);
  EXPECT_EQ(after.acceleration_m_s2.norm(), 0.0);
}

TEST(WaypointPath, VelocitiesAreTheDerivativesOfThePose) {
  const WaypointPath path = square_turn();
  const sim::Time h = sim::kMicrosecond;
  for (sim::Time t : {300 * sim::kMillisecond, 1700 * sim::kMillisecond, 3500 * sim::kMillisecond}) {
    const PathSample s = path_at(path, t);
    const PathSample a = path_at(path, t - h), b = path_at(path, t + h);
    const Eigen::Vector3d v = (b.position_m - a.position_m) / sim::to_seconds(2 * h);
    EXPECT_LT((v - s.velocity_m_s).norm(), 1e-6);
    const Eigen::Vector3d acceleration = (b.velocity_m_s - a.velocity_m_s) / sim::to_seconds(2 * h);
    EXPECT_LT((acceleration - s.acceleration_m_s2).norm(), 1e-5);
    // World angular velocity from the rotation between the two neighbours.
    const Eigen::AngleAxisd turn(b.orientation * a.orientation.conjugate());
    const Eigen::Vector3d w = turn.axis() * turn.angle() / sim::to_seconds(2 * h);
    EXPECT_LT((w - s.angular_velocity_rad_s).norm(), 1e-5);
  }
}

TEST(WaypointPath, VelocityIsContinuousAtInteriorWaypoints) {
  const WaypointPath path = square_turn();
  for (std::size_t i = 1; i + 1 < path.waypoints.size(); ++i) {
    const sim::Time t = path.waypoints[i].time;
    const PathSample before = path_at(path, t - 1), after = path_at(path, t + 1);
    EXPECT_LT((before.velocity_m_s - after.velocity_m_s).norm(), 1e-6);
    EXPECT_LT((before.angular_velocity_rad_s - after.angular_velocity_rad_s).norm(), 1e-6);
  }
  // The Catmull-Rom tangent at waypoint 1: (p2 - p0) / (t2 - t0).
  const PathSample at1 = path_at(path, sim::kSecond);
  EXPECT_LT((at1.velocity_m_s - Eigen::Vector3d(1.0, 1.0, 0.2) / 3.0).norm(), 1e-12);
}

TEST(WaypointPath, ValidationNamesTheWaypoint) {
  WaypointPath path = square_turn();
  path.waypoints[2].time = path.waypoints[1].time;
  path.waypoints[3].yaw_rad = std::nan("");
  const sim::Problems problems = path.validate();
  EXPECT_THAT(problems, ::testing::Contains(::testing::HasSubstr("waypoints/2/time: expected a time after the previous")));
  EXPECT_THAT(problems, ::testing::Contains(::testing::HasSubstr("waypoints/3/yaw_rad: expected a finite number")));
  EXPECT_THAT(WaypointPath{}.validate(), ::testing::Contains(::testing::HasSubstr("waypoints: expected at least 1")));
}

TEST(Rig, BodyFollowsThePathInTheWorld) {
  sim::World world{sim::WorldParams{}};
  RigParams params;
  params.path = square_turn();
  Rig rig(world, params);
  double worst_position = 0.0, worst_angle = 0.0;
  while (world.time() < 5 * sim::kSecond) {
    rig.apply_controls(world.time());
    world.step();
    const PathSample expected = path_at(params.path, world.time());
    worst_position = std::max(worst_position, (rig.state().pose.position - expected.position_m).norm());
    worst_angle = std::max(worst_angle, angle_between(rig.state().pose.orientation, expected.orientation));
  }
  // One step of ODE's integration from the exact pose at the step's start.
  EXPECT_LT(worst_position, 1e-5);
  EXPECT_LT(worst_angle, 1e-5);
  EXPECT_LT((rig.state().pose.position - params.path.waypoints.back().position_m).norm(), 1e-12);
}

TEST(Rig, PushesABodyInItsWayAndIsNotPushedBack) {
  sim::World world{sim::WorldParams{}};
  RigParams params;
  params.body_size_m = Eigen::Vector3d(0.05, 0.2, 0.05);
  params.path.waypoints = {{0, Eigen::Vector3d(0.0, 0.0, 0.025), 0.0, 0.0, 0.0},
                           {2 * sim::kSecond, Eigen::Vector3d(1.0, 0.0, 0.025), 0.0, 0.0, 0.0}};
  Rig rig(world, params);
  sim::BodySpec box;
  box.name = "box";
  box.shape.size = Eigen::Vector3d(0.05, 0.05, 0.05);
  box.mass_kg = 0.5;
  box.pose.position = Eigen::Vector3d(0.3, 0.0, 0.025);
  const sim::BodyIndex pushed = world.add_body(box);
  while (world.time() < 2 * sim::kSecond) {
    rig.apply_controls(world.time());
    world.step();
  }
  EXPECT_GT(world.body_state(pushed).pose.position.x(), 0.9);
  // The contact (and the one with the ground it slides on) never moved the rig off its path.
  EXPECT_LT((rig.state().pose.position - path_at(params.path, world.time()).position_m).norm(), 1e-5);
  rig.apply_controls(world.time());
  EXPECT_EQ(rig.state().pose.position, Eigen::Vector3d(1.0, 0.0, 0.025));
}

TEST(Rig, DisabledStopsWhereItIs) {
  sim::World world{sim::WorldParams{}};
  RigParams params;
  params.path = square_turn();
  Rig rig(world, params);
  for (int i = 0; i < 500; ++i) {
    rig.apply_controls(world.time());
    world.step();
  }
  rig.disable();
  const Eigen::Vector3d stopped = rig.state().pose.position;
  for (int i = 0; i < 500; ++i) {
    rig.apply_controls(world.time());
    world.step();
  }
  EXPECT_EQ(rig.state().pose.position, stopped);
}

}  // namespace
}  // namespace mite::robots
