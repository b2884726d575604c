#include "scenarios/tasks/mission_estimate.hpp"

#include <algorithm>
#include <iterator>

#include "scenarios/tasks/mission_geometry.hpp"

namespace mite::scenarios {
namespace {

// A range reading turned into a height: qx^2, qy^2 and the range's product (3 MACs), the sum's
// doubling and the subtraction from 1 (2 element-wise ops).
constexpr std::int64_t kRangeToHeightMacs = 3;
constexpr std::int64_t kRangeToHeightElementwiseOps = 2;
// Two VO poses' difference (inverse of a rigid transform times another): the transposed rotation
// applied to the translation difference (9) and the rotation product (27).
constexpr std::int64_t kPoseDifferenceMacs = 36;

}  // namespace

estimate::EstimatedState true_state(const sim::BodyState& s) { return {0, s.pose.position, s.linear_velocity, s.pose.orientation}; }

void MissionEstimate::start(const sim::BodyState& truth) {
  floor_height_m_ = truth.pose.position.z();
  if (m_.state_source == StateSource::estimate)
    estimator_.emplace(true_state(truth), estimate::EstimatorParams{m_.buffer_s, m_.velocity_gain, m_.height_gain, m_.height_velocity_gain});
}

sim::OpCounts MissionEstimate::add_imu(const robots::ImuSample& s, const Eigen::Vector3d& gravity) {
  if (!estimator_) return {};
  const sim::OpCounts ops = estimator_->add_imu(navigate::InertialSample{s.time, s.specific_force_m_s2, s.angular_rate_rad_s}, gravity);
  history_.push_back(estimated());
  while (!history_.empty() && history_.front().time < s.time - sim::from_seconds(m_.buffer_s)) history_.pop_front();
  return ops;
}

// The z component of the body's -z axis is 1 - 2 (qx^2 + qy^2); the floor is the world's plane
// z = 0, under a body clear of obstacles.
sim::OpCounts MissionEstimate::add_altimeter(const robots::AltimeterReading& reading) {
  if (!estimator_ || !reading.range_m) return {};
  const Eigen::Quaterniond& q = estimator_->current().world_from_body;
  const double height = *reading.range_m * (1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
  sim::OpCounts ops = estimator_->correct_height(reading.time, height);
  ops.macs_fp32 += kRangeToHeightMacs;
  ops.elementwise_ops += kRangeToHeightElementwiseOps;
  return ops;
}

sim::OpCounts MissionEstimate::add_pose(sim::Time measured_at, const Eigen::Isometry3d& world_from_body, bool updated) {
  if (!estimator_) return {};
  sim::OpCounts ops;
  const Eigen::Isometry3d pose = m_.ground_robot ? on_floor(world_from_body, floor_height_m_) : world_from_body;
  if (m_.poses == PoseCorrection::absolute) {
    ops += estimator_->correct(measured_at, pose);
  } else if (previous_pose_ && updated) {
    // VO's motion since its previous delivered pose (frame-independent: VO's own world frame
    // cancels). A pose VO did not update says nothing of the motion up to its frame (it is the
    // previous pose again, and VO's chain carries on from it): no correction, but the next
    // displacement starts there, from the estimate then.
    ops += estimator_->correct_displacement(previous_pose_->first, measured_at, previous_pose_->second.inverse() * pose);
    ops.macs_fp32 += kPoseDifferenceMacs;
  }
  previous_pose_ = {measured_at, pose};
  return ops;
}

estimate::EstimatedState MissionEstimate::estimated() const {
  return m_.ground_robot ? on_floor(estimator_->current(), floor_height_m_) : estimator_->current();
}

estimate::EstimatedState MissionEstimate::feedback(const sim::BodyState& truth) const {
  return estimator_ ? estimated() : true_state(truth);
}

estimate::StateAt MissionEstimate::replayed_at(sim::Time t) const {
  if (!estimator_) return {};
  estimate::StateAt at = estimator_->state_at(t);
  if (at.state && m_.ground_robot) at.state = on_floor(*at.state, floor_height_m_);
  return at;
}

estimate::EstimatedState MissionEstimate::kept_at(sim::Time t, const estimate::EstimatedState& fallback) const {
  const auto after = std::upper_bound(history_.begin(), history_.end(), t,
                                      [](sim::Time v, const estimate::EstimatedState& s) { return v < s.time; });
  return after == history_.begin() ? fallback : *std::prev(after);
}

}  // namespace mite::scenarios
