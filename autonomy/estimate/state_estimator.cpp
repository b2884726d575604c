#include "autonomy/estimate/state_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace mite::estimate {
namespace {

navigate::InertialState to_inertial(const EstimatedState& s) {
  navigate::InertialState i;
  i.time = s.time;
  i.position_m = s.position_m;
  i.velocity_m_s = s.velocity_m_s;
  i.world_from_body = s.world_from_body.normalized();
  return i;
}

// One IMU interval propagated, counted by navigate's rule; a sample not after the state is none.
void advance(navigate::InertialState& state, const navigate::InertialSample& sample, const Eigen::Vector3d& gravity,
             sim::OpCounts& ops) {
  if (sample.time <= state.time) return;
  navigate::propagate(state, sample, gravity);
  ops.macs_fp32 += static_cast<std::int64_t>(navigate::kInertialMacsPerSample);
}

// `sample`'s readings over the part of its interval up to `until`.
navigate::InertialSample clipped(navigate::InertialSample sample, sim::Time until) {
  sample.time = until;
  return sample;
}

}  // namespace

sim::Problems EstimatorParams::validate() const {
  sim::Problems problems;
  sim::require_in(problems, "buffer_s", buffer_s, 1e-9, 3600.0);
  sim::require_in(problems, "velocity_gain", velocity_gain, 0.0, 1.0);
  sim::require_in(problems, "height_gain", height_gain, 0.0, 1.0);
  sim::require_in(problems, "height_velocity_gain", height_velocity_gain, 0.0, 1.0);
  return problems;
}

StateEstimator::StateEstimator(const EstimatedState& start, const EstimatorParams& params)
    : params_(params), anchor_(to_inertial(start)), previous_fix_time_(start.time), newest_(anchor_) {
  sim::throw_if_any(params.validate(), "state estimator");
  publish(newest_);
}

const EstimatedState& StateEstimator::current() const { return current_; }

void StateEstimator::publish(const navigate::InertialState& state) {
  newest_ = state;
  current_.time = state.time;
  current_.position_m = state.position_m;
  current_.velocity_m_s = state.velocity_m_s;
  current_.world_from_body = state.world_from_body;
}

sim::OpCounts StateEstimator::add_imu(const navigate::InertialSample& sample, const Eigen::Vector3d& gravity_m_s2) {
  sim::OpCounts ops;
  if (sample.time <= newest_.time) return ops;
  navigate::InertialState next = newest_;
  advance(next, sample, gravity_m_s2, ops);
  entries_.push_back(Entry{sample, gravity_m_s2, next, {}});
  publish(next);
  trim();
  return ops;
}

void StateEstimator::trim() {
  // Keep every sample whose interval reaches into the last buffer_s; the state after a dropped
  // sample becomes the anchor, the oldest time a measurement can still be placed at.
  const sim::Time oldest_kept = newest_.time - sim::from_seconds(params_.buffer_s);
  while (!entries_.empty() && entries_.front().after.time <= oldest_kept) {
    anchor_ = entries_.front().after;
    entries_.pop_front();
  }
}

sim::OpCounts StateEstimator::correct(sim::Time measured_at, const Eigen::Isometry3d& world_from_body) {
  return apply_fix(measured_at, world_from_body.translation(), Eigen::Quaterniond(world_from_body.rotation()).normalized(), {});
}

sim::OpCounts StateEstimator::correct_displacement(sim::Time from, sim::Time to, const Eigen::Isometry3d& body_from_body) {
  StateAt start = state_at(from);
  if (!start.state) {
    ++drops_.too_old;
    return start.ops;
  }
  start.ops.macs_fp32 += kDisplacementMacs;
  const Eigen::Vector3d position = start.state->position_m + start.state->world_from_body * body_from_body.translation();
  return apply_fix(to, position, std::nullopt, start.ops);
}

sim::OpCounts StateEstimator::apply_fix(sim::Time measured_at, const Eigen::Vector3d& position,
                                        const std::optional<Eigen::Quaterniond>& attitude, sim::OpCounts ops) {
  const std::size_t first_after = first_sample_after(measured_at, ops);
  if (measured_at < anchor_.time) {
    ++drops_.too_old;
    return ops;
  }
  if (last_fix_ && measured_at <= last_fix_->time) {
    ++drops_.out_of_order;
    return ops;
  }

  const navigate::InertialState prior = state_before(measured_at, first_after, ops);

  // The reset: the measured pose, and a velocity nudged by the innovation spread over the time
  // since the previous correction (a velocity error e makes a position error e x that time).
  navigate::InertialState fixed = prior;
  const Eigen::Vector3d innovation = position - prior.position_m;
  const double since_s = sim::to_seconds(measured_at - previous_fix_time_);
  if (since_s > 0.0) fixed.velocity_m_s += (params_.velocity_gain / since_s) * innovation;
  if (height_readings_ > 0) {
    // The altimeter owns the height: the pose sets the horizontal position only.
    fixed.velocity_m_s.z() = prior.velocity_m_s.z();
    fixed.position_m.head<2>() = position.head<2>();
  } else {
    fixed.position_m = position;
  }
  if (attitude) fixed.world_from_body = *attitude;
  ops.macs_fp32 += kCorrectionMacs;
  ops.elementwise_ops += kCorrectionElementwiseOps;
  last_fix_ = fixed;
  previous_fix_time_ = measured_at;
  ++corrections_;

  // Replay: the rest of the straddling sample, then every later one.
  navigate::InertialState state = fixed;
  for (auto it = entries_.begin() + static_cast<std::ptrdiff_t>(first_after); it != entries_.end(); ++it) {
    advance(state, it->sample, it->gravity_m_s2, ops);
    for (const HeightReading& h : it->heights) apply_height(state, h, ops);
    it->after = state;
  }
  publish(state);
  return ops;
}

std::size_t StateEstimator::first_sample_after(sim::Time t, sim::OpCounts& ops) const {
  const auto it = std::upper_bound(entries_.begin(), entries_.end(), t, [&ops](sim::Time v, const Entry& e) {
    ++ops.comparisons;
    return v < e.sample.time;
  });
  return static_cast<std::size_t>(it - entries_.begin());
}

// From the newest state at or before t (a buffered one, the anchor, or the last correction if
// that lies inside the same sample interval or at its end: a correction's replay starts after
// its time, so a sample taken at that very time keeps the state before it), over the part of the
// straddling sample up to t, or with the newest readings held past the newest sample.
navigate::InertialState StateEstimator::state_before(sim::Time t, std::size_t first_after, sim::OpCounts& ops) const {
  navigate::InertialState state = first_after == 0 ? anchor_ : entries_[first_after - 1].after;
  if (last_fix_ && last_fix_->time >= state.time && last_fix_->time <= t) state = *last_fix_;
  if (first_after < entries_.size()) {
    advance(state, clipped(entries_[first_after].sample, t), entries_[first_after].gravity_m_s2, ops);
  } else if (!entries_.empty()) {
    advance(state, clipped(entries_.back().sample, t), entries_.back().gravity_m_s2, ops);
  }
  state.time = t;  // with no sample at all, the state is held still up to t
  return state;
}

StateAt StateEstimator::state_at(sim::Time t) const {
  StateAt at;
  const std::size_t first_after = first_sample_after(t, at.ops);
  if (t < anchor_.time) return at;
  const navigate::InertialState s = state_before(t, first_after, at.ops);
  at.state = EstimatedState{s.time, s.position_m, s.velocity_m_s, s.world_from_body};
  return at;
}

void StateEstimator::apply_height(navigate::InertialState& state, const HeightReading& reading, sim::OpCounts& ops) const {
  const double innovation = reading.height_m - state.position_m.z();
  state.position_m.z() += params_.height_gain * innovation;
  if (reading.interval_s > 0.0) state.velocity_m_s.z() += (params_.height_velocity_gain / reading.interval_s) * innovation;
  ops.macs_fp32 += kHeightMacs;
  ops.elementwise_ops += kHeightElementwiseOps;
}

sim::OpCounts StateEstimator::correct_height(sim::Time measured_at, double height_m) {
  sim::OpCounts ops;
  HeightReading reading{height_m, previous_height_time_ ? sim::to_seconds(measured_at - *previous_height_time_) : 0.0};
  previous_height_time_ = measured_at;
  ++height_readings_;
  navigate::InertialState state = newest_;
  apply_height(state, reading, ops);
  // Kept where a replay will meet it: with the newest sample when the estimate is that sample's
  // state, and in the last correction's state when that is the estimate (a pose measured after
  // the newest sample).
  if (!entries_.empty() && entries_.back().after.time == newest_.time) {
    entries_.back().heights.push_back(reading);
    entries_.back().after = state;
  }
  if (last_fix_ && last_fix_->time == newest_.time) last_fix_ = state;
  publish(state);
  return ops;
}

}  // namespace mite::estimate
