#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <type_traits>
#include <utility>

#include "sim/world.hpp"

using namespace mite::sim;

namespace {
BodySpec sphere(double z, double radius = 0.05) {
  BodySpec b;
  b.name = "ball";
  b.shape.kind = ShapeKind::sphere;
  b.shape.radius = radius;
  b.mass_kg = 0.1;
  b.pose.position = {0, 0, z};
  return b;
}
}  // namespace

TEST(World, FreeFallMatchesTheAnalyticSolution) {
  WorldParams p;
  p.ground = false;
  p.dt = kMillisecond;
  World w(p);
  const auto i = w.add_body(sphere(10.0));
  const int steps = 1000;  // 1 s
  for (int k = 0; k < steps; ++k) w.step();
  const double t = 1.0;
  const auto s = w.body_state(i);
  EXPECT_NEAR(s.linear_velocity.z(), -9.81 * t, 1e-9);
  // Semi-implicit Euler: z = z0 - g dt^2 n(n+1)/2; within g*dt*t of the analytic z0 - g t^2 / 2.
  EXPECT_NEAR(s.pose.position.z(), 10.0 - 0.5 * 9.81 * t * t, 9.81 * 1e-3 * t);
  EXPECT_NEAR(s.pose.position.z(), 10.0 - 9.81 * 1e-6 * steps * (steps + 1) / 2.0, 1e-9);
  EXPECT_EQ(w.time(), kSecond);
}

TEST(World, BallComesToRestOnTheGround) {
  WorldParams p;
  World w(p);
  const auto i = w.add_body(sphere(0.3));
  for (int k = 0; k < 2000; ++k) w.step();
  const auto s = w.body_state(i);
  EXPECT_NEAR(s.pose.position.z(), 0.05, 2e-3);
  EXPECT_LT(s.linear_velocity.norm(), 1e-2);
}

TEST(World, SlidingBlockDeceleratesAtMuG) {
  WorldParams p;
  p.ground_surface.friction = 0.5;
  World w(p);
  BodySpec b;
  b.name = "block";
  b.shape.kind = ShapeKind::box;
  b.shape.size = {0.1, 0.1, 0.05};
  b.mass_kg = 0.2;
  b.pose.position = {0, 0, 0.025};
  b.linear_velocity = {2.0, 0, 0};
  b.surface.friction = 0.5;
  const auto i = w.add_body(b);
  for (int k = 0; k < 50; ++k) w.step();  // settle contact
  const double v0 = w.body_state(i).linear_velocity.x();
  const int steps = 200;
  for (int k = 0; k < steps; ++k) w.step();
  const double v1 = w.body_state(i).linear_velocity.x();
  const double decel = (v0 - v1) / (steps * 1e-3);
  EXPECT_NEAR(decel, 0.5 * 9.81, 0.05 * 0.5 * 9.81);  // within 5 %
  EXPECT_GT(v1, 0.0);
}

TEST(World, StaticObstaclesStopBodies) {
  WorldParams p;
  p.ground = false;
  World w(p);
  ObstacleSpec floor;
  floor.name = "slab";
  floor.shape.kind = ShapeKind::box;
  floor.shape.size = {1, 1, 0.1};
  floor.pose.position = {0, 0, -0.05};
  w.add_obstacle(floor);
  const auto i = w.add_body(sphere(0.2));
  for (int k = 0; k < 1500; ++k) w.step();
  EXPECT_NEAR(w.body_state(i).pose.position.z(), 0.05, 2e-3);
}

// The probe a kinematic body checks its next step with: how deep a box would sink into a wall,
// 0 clear of it, and the ground never counts.
TEST(World, ObstaclePenetrationIsTheDepthIntoTheObstaclesNotTheGround) {
  World w(WorldParams{});
  ObstacleSpec wall;
  wall.name = "wall";
  wall.shape.kind = ShapeKind::box;
  wall.shape.size = {0.1, 2, 1};
  wall.pose.position = {1.05, 0, 0.5};  // its face at x = 1
  w.add_obstacle(wall);
  Shape box;
  box.kind = ShapeKind::box;
  box.size = {0.2, 0.2, 0.2};
  Pose at;
  at.position = {0.85, 0, 0.05};  // 5 cm into the ground, clear of the wall by 5 cm
  EXPECT_EQ(w.obstacle_penetration_m(box, at), 0.0);
  at.position.x() = 0.92;  // its front face 2 cm into the wall
  EXPECT_NEAR(w.obstacle_penetration_m(box, at), 0.02, 1e-9);
  at.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));
  at.position.x() = 0.9;  // turned 45 degrees: its corner reaches 0.9 + 0.1 * sqrt(2)
  EXPECT_NEAR(w.obstacle_penetration_m(box, at), 0.1 * std::sqrt(2.0) - 0.1, 1e-9);
  EXPECT_EQ(w.body_count(), 0u) << "the probe is no body";
}

TEST(World, DivergenceNamesTheBodyAndTime) {
  WorldParams p;
  p.ground = false;
  p.max_speed_m_s = 5.0;
  World w(p);
  w.add_body(sphere(100.0));
  try {
    for (int k = 0; k < 10000; ++k) w.step();
    FAIL() << "expected divergence";
  } catch (const PhysicsDivergence& e) {
    EXPECT_EQ(e.body(), "ball");
    // v = g t exceeds 5 m/s after 510 steps of 1 ms.
    EXPECT_EQ(e.at(), 510 * kMillisecond);
    EXPECT_NE(std::string(e.what()).find("'ball'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("0.510000000 s"), std::string::npos);
  }
}

TEST(World, NonFiniteStateIsDivergence) {
  WorldParams p;
  p.ground = false;
  World w(p);
  const auto i = w.add_body(sphere(1.0));
  w.add_force(i, {std::nan(""), 0, 0});
  EXPECT_THROW(w.step(), PhysicsDivergence);
}

TEST(World, NonFiniteTorqueIsDivergenceNotAnAbort) {
  // ODE normalises the integrated quaternion inside its step and aborts the process on a NaN one;
  // the world turns that into a PhysicsDivergence naming the body.
  WorldParams p;
  p.ground = false;
  World w(p);
  const auto i = w.add_body(sphere(1.0));
  w.step();
  w.add_torque(i, {0, std::nan(""), 0});
  try {
    w.step();
    FAIL() << "expected divergence";
  } catch (const PhysicsDivergence& e) {
    EXPECT_EQ(e.body(), "ball");
    EXPECT_EQ(e.at(), 2 * kMillisecond);
    EXPECT_NE(std::string(e.what()).find("physics diverged: body 'ball'"), std::string::npos) << e.what();
  }
  // Every divergence is a numeric divergence: runners stop on the base type (exit 3).
  static_assert(std::is_base_of_v<NumericDivergence, PhysicsDivergence>);
}

namespace {
std::uint64_t pile_hash(std::uint64_t seed) {
  WorldParams p;
  p.seed = seed;
  World w(p);
  for (int k = 0; k < 30; ++k) {
    BodySpec b;
    b.name = "box" + std::to_string(k);
    b.shape.size = {0.1, 0.1, 0.1};
    b.mass_kg = 0.1;
    b.pose.position = {0.03 * (k % 5), 0.02 * (k % 3), 0.06 + 0.11 * k};
    b.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()));
    w.add_body(b);
  }
  for (int k = 0; k < 1500; ++k) w.step();
  StateHash h;
  w.hash_state(h);
  return h.value();
}
}  // namespace

TEST(World, ContactScenesRepeatBitForBitInOneProcess) {
  // ODE's quickstep draws from a process-wide random state; the world saves and restores it,
  // so the same scene run twice (and interleaved with another seed) gives the same bits.
  const auto a = pile_hash(1);
  const auto other = pile_hash(2);
  const auto b = pile_hash(1);
  EXPECT_EQ(a, b);
  (void)other;
}

// ODE's seed comes from the named stream "ode": seeds that differ only in their upper 32 bits,
// or are each other's complement, no longer give ODE the same seed (they did when the halves
// were XOR-folded: 1 and 2^32, 0 and 2^64 - 1, 2^32 + 1 and 0), and the contact scene differs.
TEST(World, SixtyFourBitSeedsGiveOdeDistinctSeeds) {
  constexpr std::uint64_t kHigh = 1ull << 32, kAll = ~0ull;
  const std::pair<std::uint64_t, std::uint64_t> folded_alike[] = {{1, kHigh}, {0, kAll}, {0, kHigh + 1}, {7, (7ull << 32)}};
  for (const auto& [a, b] : folded_alike) EXPECT_NE(ode_random_seed(a), ode_random_seed(b)) << a << " and " << b;
  EXPECT_NE(pile_hash(1), pile_hash(kHigh));
  // Distinct over seeds that differ in one bit, any of the 64, and the value fits ODE's 32 bits.
  std::set<unsigned long> seen;
  for (int bit = 0; bit < 64; ++bit) {
    const unsigned long s = ode_random_seed(1ull << bit);
    EXPECT_LE(s, 0xFFFFFFFFul);
    seen.insert(s);
  }
  seen.insert(ode_random_seed(0));
  EXPECT_EQ(seen.size(), 65u);
  EXPECT_EQ(ode_random_seed(12345), ode_random_seed(12345));
}

// A range sensor's ray: the floor straight down, longer when tilted (h / cos), an obstacle's top
// when over it, nothing beyond the ray's length, and bodies are not seen.
TEST(World, ARayMeetsTheFloorAndObstacleTopsButNotBodies) {
  World w(WorldParams{});
  ObstacleSpec crate;
  crate.name = "crate";
  crate.shape.kind = ShapeKind::box;
  crate.shape.size = {0.3, 0.3, 0.3};
  crate.pose.position = {1.0, 0.0, 0.15};
  w.add_obstacle(crate);
  w.add_body(sphere(0.2));  // below the first ray's start: not seen
  const Eigen::Vector3d down(0, 0, -1);
  EXPECT_NEAR(w.ray_distance({0, 0, 0.4}, down, 2.0).value_or(-1), 0.4, 1e-12);
  const double tilt = 0.3;
  EXPECT_NEAR(w.ray_distance({0, 0, 0.4}, Eigen::Vector3d(std::sin(tilt), 0, -std::cos(tilt)), 2.0).value_or(-1),
              0.4 / std::cos(tilt), 1e-12);
  EXPECT_NEAR(w.ray_distance({1.0, 0.05, 0.4}, down, 2.0).value_or(-1), 0.1, 1e-12);
  EXPECT_FALSE(w.ray_distance({0, 0, 0.4}, down, 0.3).has_value());
  EXPECT_FALSE(w.ray_distance({0, 0, 0.4}, Eigen::Vector3d(0, 0, 1), 2.0).has_value());
}
