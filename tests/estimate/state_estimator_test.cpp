#include "autonomy/estimate/state_estimator.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include <gtest/gtest.h>

namespace mite::estimate {
namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
constexpr sim::Time kImuPeriod = 10 * sim::kMillisecond;  // 100 Hz in the scripted sequences

// A constant specific force (body frame) and no rotation: the world acceleration is
// R f + g, constant while the orientation is, so every expected number below is a parabola.
const Eigen::Vector3d kForce(0.2, -0.1, 9.81 + 0.3);

navigate::InertialSample still_sample(sim::Time t) { return {t, kForce, Eigen::Vector3d::Zero()}; }

// Feeds the scripted samples at kImuPeriod after `from` up to and including `to`.
void feed(StateEstimator& estimator, sim::Time from, sim::Time to) {
  for (sim::Time t = from + kImuPeriod; t <= to; t += kImuPeriod) estimator.add_imu(still_sample(t), kGravity);
}

Eigen::Isometry3d pose(const Eigen::Vector3d& position, double yaw_rad) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = position;
  return p;
}

TEST(StateEstimator, ImuOnlyIsNavigatesDeadReckoningAndCostsItsMacs) {
  StateEstimator estimator(EstimatedState{}, EstimatorParams{});
  const sim::OpCounts ops = estimator.add_imu(still_sample(kImuPeriod), kGravity);
  EXPECT_EQ(ops.macs_fp32, static_cast<std::int64_t>(navigate::kInertialMacsPerSample));
  EXPECT_EQ(ops.total_macs(), 52);
  const Eigen::Vector3d a = kForce + kGravity;
  EXPECT_NEAR((estimator.current().velocity_m_s - a * 0.01).norm(), 0.0, 1e-15);
  EXPECT_NEAR((estimator.current().position_m - 0.5 * a * 1e-4).norm(), 0.0, 1e-15);
  // A sample not after the estimate's time is neither taken in nor kept, and costs nothing.
  EXPECT_EQ(estimator.add_imu(still_sample(kImuPeriod), kGravity), sim::OpCounts{});
  EXPECT_EQ(estimator.buffered_samples(), 1u);
}

// The acceptance test of latency: a pose measured at m = t - L and delivered at t leaves the
// estimate equal to that pose propagated by the IMU from m to t; the velocity is the prior's at m
// nudged by gain x innovation / (m - start). Expected numbers by the closed-form parabola.
TEST(StateEstimator, WithLatencyTheStateIsTheMeasurementAtTMinusLPropagatedToT) {
  EstimatorParams params;
  params.velocity_gain = 0.5;
  StateEstimator estimator(EstimatedState{}, params);
  const sim::Time t = sim::kSecond;
  const sim::Time m = 735 * sim::kMillisecond;  // inside the sample interval (0.73, 0.74]
  feed(estimator, 0, t);

  const Eigen::Vector3d measured(1.0, 2.0, 3.0);
  const double yaw = 0.4;
  const sim::OpCounts ops = estimator.correct(m, pose(measured, yaw));

  const double ms = 0.735, ls = 1.0 - 0.735;
  const Eigen::Vector3d a1 = kForce + kGravity;  // level, before the correction
  const Eigen::Vector3d prior_position = 0.5 * a1 * ms * ms;
  const Eigen::Vector3d prior_velocity = a1 * ms;
  const Eigen::Vector3d fixed_velocity = prior_velocity + (0.5 / ms) * (measured - prior_position);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d a2 = r * kForce + kGravity;  // turned by the measured yaw
  const Eigen::Vector3d expected_position = measured + fixed_velocity * ls + 0.5 * a2 * ls * ls;
  const Eigen::Vector3d expected_velocity = fixed_velocity + a2 * ls;

  const EstimatedState& now = estimator.current();
  EXPECT_EQ(now.time, t);
  EXPECT_LT((now.position_m - expected_position).norm(), 1e-12) << now.position_m.transpose();
  EXPECT_LT((now.velocity_m_s - expected_velocity).norm(), 1e-12) << now.velocity_m_s.transpose();
  EXPECT_NEAR(now.world_from_body.angularDistance(Eigen::Quaterniond(r)), 0.0, 1e-12);

  // Ops: the correction's own arithmetic, the propagation up to m inside the straddling sample,
  // and the replay of 27 intervals (the rest of (0.73, 0.74], then 0.75 ... 1.00).
  EXPECT_EQ(ops.macs_fp32, kCorrectionMacs + 52 * (1 + 27));
  EXPECT_EQ(ops.elementwise_ops, kCorrectionElementwiseOps);
  EXPECT_GE(ops.comparisons, 6);  // binary search over 100 samples: about log2(101)
  EXPECT_LE(ops.comparisons, 7);

  // Later samples continue from the corrected state.
  estimator.add_imu(still_sample(t + kImuPeriod), kGravity);
  const double l2 = ls + 0.01;
  EXPECT_LT((estimator.current().position_m - (measured + fixed_velocity * l2 + 0.5 * a2 * l2 * l2)).norm(), 1e-12);
}

TEST(StateEstimator, AMeasurementOnASampleTimeReplaysOnlyTheLaterSamples) {
  EstimatorParams params;
  params.velocity_gain = 0.0;
  StateEstimator estimator(EstimatedState{}, params);
  feed(estimator, 0, sim::kSecond);
  const sim::OpCounts ops = estimator.correct(900 * sim::kMillisecond, pose({0.5, 0.0, 0.0}, 0.0));
  EXPECT_EQ(ops.macs_fp32, kCorrectionMacs + 52 * 10);  // 0.91 ... 1.00
  // Gain 0: the velocity is the IMU's own, the position the measurement's plus 0.1 s of it.
  const Eigen::Vector3d a = kForce + kGravity;
  const Eigen::Vector3d v = a * 0.9;
  EXPECT_LT((estimator.current().velocity_m_s - (v + a * 0.1)).norm(), 1e-12);
  EXPECT_LT((estimator.current().position_m - (Eigen::Vector3d(0.5, 0, 0) + v * 0.1 + 0.5 * a * 0.01)).norm(), 1e-12);
}

TEST(StateEstimator, MeasurementsOlderThanTheBufferAreDropped) {
  EstimatorParams params;
  params.buffer_s = 0.1;
  StateEstimator estimator(EstimatedState{}, params);
  feed(estimator, 0, sim::kSecond);
  // Samples up to 0.90 s fell out of the 0.1 s buffer: the state after 0.90 s is the oldest one
  // a measurement can be placed at.
  EXPECT_EQ(estimator.buffered_samples(), 10u);
  const EstimatedState before = estimator.current();
  const sim::OpCounts dropped = estimator.correct(890 * sim::kMillisecond, pose({5, 5, 5}, 1.0));
  EXPECT_EQ(dropped.total_macs(), 0);
  EXPECT_EQ(estimator.drops().too_old, 1);
  EXPECT_EQ(estimator.current().position_m, before.position_m);
  EXPECT_EQ(estimator.current().velocity_m_s, before.velocity_m_s);
  EXPECT_EQ(estimator.corrections(), 0);
  // The oldest state still buffered takes a measurement.
  const sim::OpCounts kept = estimator.correct(900 * sim::kMillisecond, pose({5, 5, 5}, 1.0));
  EXPECT_EQ(kept.macs_fp32, kCorrectionMacs + 52 * 10);
  EXPECT_EQ(estimator.corrections(), 1);
  EXPECT_GT((estimator.current().position_m - before.position_m).norm(), 1.0);
}

TEST(StateEstimator, OutOfOrderMeasurementsAreDropped) {
  StateEstimator estimator(EstimatedState{}, EstimatorParams{});
  feed(estimator, 0, sim::kSecond);
  estimator.correct(800 * sim::kMillisecond, pose({1, 0, 0}, 0.0));
  const EstimatedState after_newer = estimator.current();
  // Measured before (or at) the one already applied: it would undo it, so it is dropped.
  EXPECT_EQ(estimator.correct(700 * sim::kMillisecond, pose({-3, 0, 0}, 0.0)).total_macs(), 0);
  EXPECT_EQ(estimator.correct(800 * sim::kMillisecond, pose({-3, 0, 0}, 0.0)).total_macs(), 0);
  EXPECT_EQ(estimator.drops().out_of_order, 2);
  EXPECT_EQ(estimator.current().position_m, after_newer.position_m);
  // A newer one inside the same sample interval as a previous correction starts from that one.
  estimator.correct(803 * sim::kMillisecond, pose({1, 0, 0}, 0.0));
  estimator.correct(805 * sim::kMillisecond, pose({1, 0, 0}, 0.0));
  EXPECT_EQ(estimator.corrections(), 3);
}

TEST(StateEstimator, AMeasurementNewerThanTheImuHoldsTheNewestReadings) {
  EstimatorParams params;
  params.velocity_gain = 0.0;
  StateEstimator estimator(EstimatedState{}, params);
  feed(estimator, 0, sim::kSecond);
  const sim::OpCounts ops = estimator.correct(1050 * sim::kMillisecond, pose({2, 0, 0}, 0.0));
  EXPECT_EQ(ops.macs_fp32, kCorrectionMacs + 52);  // the held readings up to 1.05 s
  EXPECT_EQ(estimator.current().time, 1050 * sim::kMillisecond);
  const Eigen::Vector3d a = kForce + kGravity;
  EXPECT_LT((estimator.current().velocity_m_s - a * 1.05).norm(), 1e-12);
  // The next sample propagates over (1.05, 1.06].
  estimator.add_imu(still_sample(1060 * sim::kMillisecond), kGravity);
  EXPECT_LT((estimator.current().position_m - (Eigen::Vector3d(2, 0, 0) + a * 1.05 * 0.01 + 0.5 * a * 1e-4)).norm(), 1e-12);
}

// A body circling at 0.5 rad/s, nose along its path, bobbing in z; the IMU's samples are the
// exact specific force and body rate. The estimator starts 0.1 m/s wrong: dead reckoning alone
// drifts by about that times the time, perfect poses at 30 Hz keep it on the truth.
struct Circle {
  double radius = 0.5, rate = 0.5;
  Eigen::Vector3d position(double t) const { return {radius * std::cos(rate * t), radius * std::sin(rate * t), 0.3 + 0.05 * std::sin(t)}; }
  Eigen::Vector3d velocity(double t) const {
    return {-radius * rate * std::sin(rate * t), radius * rate * std::cos(rate * t), 0.05 * std::cos(t)};
  }
  Eigen::Vector3d acceleration(double t) const {
    return {-radius * rate * rate * std::cos(rate * t), -radius * rate * rate * std::sin(rate * t), -0.05 * std::sin(t)};
  }
  Eigen::Quaterniond orientation(double t) const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(rate * t + M_PI / 2, Eigen::Vector3d::UnitZ()));
  }
  // The reading over the interval ending at t: propagate holds it from the previous sample, so
  // the force is the truth's at the interval's start (where the orientation is taken) and the
  // midpoint acceleration keeps the trapezoid second-order.
  navigate::InertialSample sample(double t_prev, double t) const {
    const double mid = 0.5 * (t_prev + t);
    return {sim::from_seconds(t), orientation(t_prev).conjugate() * (acceleration(mid) - kGravity), {0.0, 0.0, rate}};
  }
};

double worst_error_after_settling(bool with_poses, sim::Time latency) {
  const Circle c;
  EstimatedState start;
  start.position_m = c.position(0.0);
  start.velocity_m_s = c.velocity(0.0) + Eigen::Vector3d(0.1, 0.0, 0.0);
  start.world_from_body = c.orientation(0.0);
  StateEstimator estimator(start, EstimatorParams{});
  constexpr sim::Time kPeriod = 2 * sim::kMillisecond;    // a 500 Hz IMU
  constexpr sim::Time kFrame = 33 * sim::kMillisecond;    // a 30 Hz camera
  double worst = 0.0;
  sim::Time next_frame = kFrame;
  for (sim::Time t = kPeriod; t <= 6 * sim::kSecond; t += kPeriod) {
    estimator.add_imu(c.sample(sim::to_seconds(t - kPeriod), sim::to_seconds(t)), kGravity);
    if (with_poses && t >= next_frame + latency) {
      const double m = sim::to_seconds(next_frame);
      Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
      truth.linear() = c.orientation(m).toRotationMatrix();
      truth.translation() = c.position(m);
      estimator.correct(next_frame, truth);
      next_frame += kFrame;
    }
    if (t >= 2 * sim::kSecond) worst = std::max(worst, (estimator.current().position_m - c.position(sim::to_seconds(t))).norm());
  }
  return worst;
}

TEST(StateEstimator, PerfectPosesKeepTheEstimateOnTheTruth) {
  EXPECT_GT(worst_error_after_settling(false, 0), 0.3);  // dead reckoning: 0.1 m/s x 4-6 s
  EXPECT_LT(worst_error_after_settling(true, 0), 1e-4);
  // Poses 100 ms late: the replay carries each one forward, the estimate stays on the truth.
  EXPECT_LT(worst_error_after_settling(true, 100 * sim::kMillisecond), 1e-4);
}

// Height readings of a body at rest 0.4 m above the floor whose accelerometer reads 0.3 m/s^2 too
// much upwards (kForce's z): dead reckoning climbs 0.5 x 0.3 x 5^2 = 3.75 m in 5 s. An
// alpha-beta filter's steady lag under a constant acceleration error a is e = a T^2 / beta before
// a reading (T the reading interval): 0.3 x 0.02^2 / 0.02 = 6 mm at the default gains and 50 Hz,
// (1 - alpha) e = 4.8 mm after it; its velocity settles where the position step alpha e cancels
// the drift between readings: v = (alpha e - a T^2 / 2) / T = 0.057 m/s.
double height_error_after(sim::Time duration, bool with_heights, StateEstimator& estimator) {
  for (sim::Time t = kImuPeriod; t <= duration; t += kImuPeriod) {
    estimator.add_imu(still_sample(t), kGravity);
    if (with_heights && t % (20 * sim::kMillisecond) == 0) estimator.correct_height(t, 0.4);
  }
  return std::abs(estimator.current().position_m.z() - 0.4);
}

EstimatedState at_height(double z) {
  EstimatedState s;
  s.position_m.z() = z;
  return s;
}

TEST(StateEstimator, HeightReadingsHoldTheHeightAgainstAnAccelerometerBias) {
  StateEstimator dead_reckoning(at_height(0.4), EstimatorParams{});
  EXPECT_GT(height_error_after(5 * sim::kSecond, false, dead_reckoning), 3.0);
  StateEstimator with_altimeter(at_height(0.4), EstimatorParams{});
  const double error = height_error_after(5 * sim::kSecond, true, with_altimeter);
  EXPECT_NEAR(error, 0.8 * 0.006, 2e-4);  // the lag the formula predicts, not an estimate pinned to the reading
  EXPECT_NEAR(with_altimeter.current().velocity_m_s.z(), (0.2 * 0.006 - 0.5 * 0.3 * 0.02 * 0.02) / 0.02, 0.002);
  EXPECT_EQ(with_altimeter.height_readings(), 250);
  // Each reading: the filter's arithmetic, counted.
  StateEstimator one(at_height(0.4), EstimatorParams{});
  one.add_imu(still_sample(kImuPeriod), kGravity);
  const sim::OpCounts ops = one.correct_height(kImuPeriod, 0.5);
  EXPECT_EQ(ops.macs_fp32, kHeightMacs);
  EXPECT_EQ(ops.elementwise_ops, kHeightElementwiseOps);
}

// Once the altimeter owns the height, a pose whose height drifted (a monocular pose's does) sets
// the horizontal position and the attitude only.
TEST(StateEstimator, APoseAfterHeightReadingsSetsOnlyTheHorizontalPosition) {
  StateEstimator estimator(at_height(0.4), EstimatorParams{});
  height_error_after(sim::kSecond, true, estimator);
  const double z_before = estimator.current().position_m.z();
  estimator.correct(sim::kSecond, pose({1.0, 2.0, 3.0}, 0.3));
  EXPECT_DOUBLE_EQ(estimator.current().position_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(estimator.current().position_m.y(), 2.0);
  EXPECT_DOUBLE_EQ(estimator.current().position_m.z(), z_before);
  // Without height readings the same pose sets the height too.
  StateEstimator no_altimeter(at_height(0.4), EstimatorParams{});
  feed(no_altimeter, 0, sim::kSecond);
  no_altimeter.correct(sim::kSecond, pose({1.0, 2.0, 3.0}, 0.3));
  EXPECT_DOUBLE_EQ(no_altimeter.current().position_m.z(), 3.0);
}

// A late pose replays the buffered samples and the height readings between them: the estimate
// is the one the same pose would have given had it arrived at once.
TEST(StateEstimator, ALatePoseReplaysTheHeightReadingsAfterIt) {
  const sim::Time m = 740 * sim::kMillisecond, t = 1500 * sim::kMillisecond;
  const Eigen::Isometry3d measured = pose({0.5, -0.2, 0.9}, 0.2);
  const auto step = [](StateEstimator& e, sim::Time at) {
    e.add_imu(still_sample(at), kGravity);
    if (at % (20 * sim::kMillisecond) == 0) e.correct_height(at, 0.4 + 0.1 * sim::to_seconds(at));
  };
  StateEstimator late(at_height(0.4), EstimatorParams{}), at_once(at_height(0.4), EstimatorParams{});
  for (sim::Time at = kImuPeriod; at <= t; at += kImuPeriod) {
    step(late, at);
    step(at_once, at);
    if (at == m) at_once.correct(m, measured);
  }
  const sim::OpCounts ops = late.correct(m, measured);
  EXPECT_LT((late.current().position_m - at_once.current().position_m).norm(), 1e-12);
  EXPECT_LT((late.current().velocity_m_s - at_once.current().velocity_m_s).norm(), 1e-12);
  // The replay: 76 samples after m and the 38 readings among them, each counted again.
  EXPECT_EQ(ops.macs_fp32, kCorrectionMacs + 52 * 76 + kHeightMacs * 38);
}

// The estimate at a past time as known now: a correction measured at a sample's very time is
// the state at that time (the sample's own stored state is the one before it), later times carry
// it forward, and a time before the buffer has none. VO's "estimate" scale takes the displacement
// between two frames this way; reading the stale state there fed each correction back into the
// next frame's scale as a jump, and the explore mission's estimate grew to 1e111 m.
TEST(StateEstimator, StateAtATimeReplaysTheCorrectionsSince) {
  StateEstimator estimator(EstimatedState{}, EstimatorParams{});
  feed(estimator, 0, sim::kSecond);
  const sim::Time m = 500 * sim::kMillisecond;  // a sample's time
  estimator.correct(m, pose({1.0, 2.0, 3.0}, 0.0));
  const StateAt at_fix = estimator.state_at(m);
  ASSERT_TRUE(at_fix.state.has_value());
  EXPECT_EQ(at_fix.state->position_m, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(at_fix.ops.macs_fp32, 0);  // no propagation: the fix is the state at m
  EXPECT_GE(at_fix.ops.comparisons, 6);
  const StateAt now = estimator.state_at(sim::kSecond);
  ASSERT_TRUE(now.state.has_value());
  EXPECT_LT((now.state->position_m - estimator.current().position_m).norm(), 1e-15);
  const StateAt between = estimator.state_at(995 * sim::kMillisecond);  // inside (0.99, 1.00]
  EXPECT_EQ(between.ops.macs_fp32, 52);
  EXPECT_FALSE(StateEstimator(EstimatedState{sim::kSecond}, EstimatorParams{}).state_at(0).state.has_value());
}

// A hovering body (the accelerometer reads exactly g up, no rotation) and a VO whose attitude has
// drifted 10 degrees in roll while its positions stay right (a monocular VO chains its rotations:
// on the quadrotor mission its attitude was 20 degrees off after a fast yaw turn). Taken as
// absolute poses, the tilted attitude rotates the specific force: once the poses stop, the
// estimate accelerates g sin 10 deg = 1.7 m/s^2 sideways and g (1 - cos 10 deg) = 0.15 m/s^2
// down, and the quadrotor's position loop flew the robot on it. Taken as displacements, the
// attitude stays the gyroscope's and the estimate stays still.
TEST(StateEstimator, ATiltedVoAttitudeBiasesTheVelocityOnlyAsAnAbsolutePose) {
  const navigate::InertialSample hover{0, Eigen::Vector3d(0.0, 0.0, 9.81), Eigen::Vector3d::Zero()};
  Eigen::Isometry3d tilted = Eigen::Isometry3d::Identity();
  tilted.linear() = Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  tilted.translation() = Eigen::Vector3d(0.0, 0.0, 0.4);
  StateEstimator absolute(at_height(0.4), EstimatorParams{}), displaced(at_height(0.4), EstimatorParams{});
  std::optional<sim::Time> previous;
  for (sim::Time t = kImuPeriod; t <= 2 * sim::kSecond; t += kImuPeriod) {
    navigate::InertialSample sample = hover;
    sample.time = t;
    absolute.add_imu(sample, kGravity);
    displaced.add_imu(sample, kGravity);
    if (t > sim::kSecond || t % (100 * sim::kMillisecond) != 0) continue;  // VO at 10 Hz for 1 s
    absolute.correct(t, tilted);
    if (previous) displaced.correct_displacement(*previous, t, tilted.inverse() * tilted);
    previous = t;
  }
  EXPECT_GT(absolute.current().velocity_m_s.head<2>().norm(), 1.0);
  EXPECT_LT(absolute.current().velocity_m_s.z(), -0.1);
  EXPECT_EQ(displaced.corrections(), 9);
  EXPECT_LT(displaced.current().velocity_m_s.norm(), 1e-12);
  EXPECT_NEAR(displaced.current().position_m.z(), 0.4, 1e-12);
  EXPECT_LT(displaced.current().world_from_body.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
}

// A displacement is anchored to the estimate: the position at `to` is the estimate at `from`
// plus the body-frame motion turned by the estimated attitude then (here yawed 90 degrees, so the
// body's +x is the world's +y), whatever VO's own world frame; it costs state_at's search and
// propagation, the rotation and the correction with its replay. From before the buffer: dropped.
TEST(StateEstimator, ADisplacementIsTheMotionFromTheEstimateAtItsStart) {
  EstimatedState start;
  start.world_from_body = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
  EstimatorParams params;
  params.velocity_gain = 0.0;
  StateEstimator estimator(start, params);
  const navigate::InertialSample still{0, start.world_from_body.conjugate() * -kGravity, Eigen::Vector3d::Zero()};
  for (sim::Time t = kImuPeriod; t <= sim::kSecond; t += kImuPeriod) {
    navigate::InertialSample sample = still;
    sample.time = t;
    estimator.add_imu(sample, kGravity);
  }
  const Eigen::Isometry3d motion = pose({0.1, 0.0, 0.0}, 0.3);  // VO's turn is not taken
  const StateAt from = estimator.state_at(500 * sim::kMillisecond);
  const sim::OpCounts ops = estimator.correct_displacement(500 * sim::kMillisecond, 800 * sim::kMillisecond, motion);
  EXPECT_LT((estimator.current().position_m - Eigen::Vector3d(0.0, 0.1, 0.0)).norm(), 1e-9);
  EXPECT_LT(estimator.current().world_from_body.angularDistance(start.world_from_body), 1e-9);
  EXPECT_EQ(ops.macs_fp32, from.ops.macs_fp32 + kDisplacementMacs + kCorrectionMacs + 52 * 20);  // 20 samples after 0.8 s replayed
  params.buffer_s = 0.2;
  StateEstimator short_buffer(start, params);
  for (sim::Time t = kImuPeriod; t <= sim::kSecond; t += kImuPeriod) {
    navigate::InertialSample sample = still;
    sample.time = t;
    short_buffer.add_imu(sample, kGravity);
  }
  short_buffer.correct_displacement(500 * sim::kMillisecond, 900 * sim::kMillisecond, motion);
  EXPECT_EQ(short_buffer.drops().too_old, 1);
  EXPECT_EQ(short_buffer.corrections(), 0);
}

TEST(StateEstimator, ParamsAreValidated) {
  EstimatorParams bad;
  bad.buffer_s = 0.0;
  bad.velocity_gain = 1.5;
  bad.height_gain = -0.1;
  bad.height_velocity_gain = 2.0;
  const sim::Problems problems = bad.validate();
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_NE(problems[0].find("buffer_s"), std::string::npos);
  EXPECT_NE(problems[1].find("velocity_gain"), std::string::npos);
  EXPECT_NE(problems[2].find("height_gain"), std::string::npos);
  EXPECT_NE(problems[3].find("height_velocity_gain"), std::string::npos);
  EXPECT_THROW(StateEstimator(EstimatedState{}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace mite::estimate
