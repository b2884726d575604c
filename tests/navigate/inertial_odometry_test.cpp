#include "autonomy/navigate/inertial_odometry.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace mite::navigate {
namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr sim::Time kPeriod = 2 * sim::kMillisecond;  // 500 Hz

TEST(InertialOdometry, OneSampleByHand) {
  InertialState state;  // at rest at the origin, level, t = 0
  propagate(state, InertialSample{10 * sim::kMillisecond, {1.0, 0.0, 9.81}, Eigen::Vector3d::Zero()}, kGravity);
  // a = R f + g = (1, 0, 0) m/s^2 over 0.01 s: v = 0.01 m/s, p = 0.5 a t^2 = 5e-5 m.
  EXPECT_DOUBLE_EQ(state.velocity_m_s.x(), 0.01);
  EXPECT_DOUBLE_EQ(state.position_m.x(), 5e-5);
  EXPECT_EQ(state.velocity_m_s.z(), 0.0);
  EXPECT_EQ(state.time, 10 * sim::kMillisecond);
  EXPECT_EQ(state.samples, 1u);
  // A sample that is not after the state's time changes nothing.
  const InertialState before = state;
  propagate(state, InertialSample{10 * sim::kMillisecond, {50.0, 0.0, 0.0}, {1.0, 0.0, 0.0}}, kGravity);
  EXPECT_EQ(state.position_m, before.position_m);
  EXPECT_EQ(state.samples, 1u);
}

TEST(InertialOdometry, ConstantAccelerationGivesTheParabola) {
  InertialState state;
  const double a = 0.5;
  for (sim::Time t = kPeriod; t <= sim::kSecond; t += kPeriod)
    propagate(state, InertialSample{t, {a, 0.0, 9.81}, Eigen::Vector3d::Zero()}, kGravity);
  EXPECT_NEAR(state.velocity_m_s.x(), a * 1.0, 1e-12);
  EXPECT_NEAR(state.position_m.x(), 0.5 * a * 1.0, 1e-12);  // trapezoidal is exact for a ramp
  EXPECT_NEAR(state.position_m.z(), 0.0, 1e-12);
  EXPECT_EQ(state.samples, 500u);
}

TEST(InertialOdometry, TurningAndDrivingInTheBodyFrame) {
  // Yawing at 0.5 rad/s for 2 s turns the body by 1 rad; a forward specific force then pushes
  // along the turned body x axis.
  InertialState state;
  sim::Time t = 0;
  for (int i = 0; i < 1000; ++i) propagate(state, InertialSample{t += kPeriod, {0.0, 0.0, 9.81}, {0.0, 0.0, 0.5}}, kGravity);
  const Eigen::AngleAxisd turned(state.world_from_body);
  EXPECT_NEAR(turned.angle(), 1.0, 1e-9);
  EXPECT_NEAR(turned.axis().z(), 1.0, 1e-9);
  EXPECT_NEAR(state.position_m.norm(), 0.0, 1e-12);
  for (int i = 0; i < 500; ++i) propagate(state, InertialSample{t += kPeriod, {0.2, 0.0, 9.81}, Eigen::Vector3d::Zero()}, kGravity);
  const Eigen::Vector3d expected = 0.5 * 0.2 * 1.0 * Eigen::Vector3d(std::cos(1.0), std::sin(1.0), 0.0);
  EXPECT_LT((state.position_m - expected).norm(), 1e-9);
}

}  // namespace
}  // namespace mite::navigate
