#include "robots/imu.hpp"

#include <algorithm>
#include <cmath>

namespace mite::robots {

sim::Problems ImuParams::validate() const {
  sim::Problems problems;
  sim::require_in(problems, "rate_hz", rate_hz, 0.01, 1e6);
  sim::require_in(problems, "gyro_noise_density_rad_s_rt_hz", gyro_noise_density_rad_s_rt_hz, 0.0, 10.0);
  sim::require_in(problems, "accel_noise_density_m_s2_rt_hz", accel_noise_density_m_s2_rt_hz, 0.0, 100.0);
  sim::require_in(problems, "gyro_bias_walk_rad_s2_rt_hz", gyro_bias_walk_rad_s2_rt_hz, 0.0, 10.0);
  sim::require_in(problems, "accel_bias_walk_m_s3_rt_hz", accel_bias_walk_m_s3_rt_hz, 0.0, 100.0);
  sim::require_above(problems, "gyro_range_rad_s", gyro_range_rad_s, 0.0);
  sim::require_above(problems, "accel_range_m_s2", accel_range_m_s2, 0.0);
  return problems;
}

ImuSample ideal_imu_reading(const sim::BodyState& state, const Eigen::Vector3d& acceleration_m_s2,
                            const Eigen::Vector3d& gravity_m_s2) {
  const Eigen::Quaterniond body_from_world = state.pose.orientation.normalized().conjugate();
  ImuSample s;
  s.specific_force_m_s2 = body_from_world * (acceleration_m_s2 - gravity_m_s2);
  s.angular_rate_rad_s = body_from_world * state.angular_velocity;
  return s;
}

sim::Time imu_period(const ImuParams& params) { return std::max<sim::Time>(1, sim::from_seconds(1.0 / params.rate_hz)); }

Imu::Imu(const ImuParams& params, sim::RandomStream noise)
    : params_(params), noise_(std::move(noise)), period_(0) {
  sim::throw_if_any(params.validate(), "imu");
  period_ = imu_period(params);
}

std::optional<ImuSample> Imu::observe(sim::Time now, const sim::BodyState& state, const Eigen::Vector3d& gravity_m_s2) {
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  if (previous_velocity_ && now > previous_velocity_->first)
    acceleration = (state.linear_velocity - previous_velocity_->second) / sim::to_seconds(now - previous_velocity_->first);
  previous_velocity_ = std::make_pair(now, state.linear_velocity);
  if (now < next_due_) return std::nullopt;
  next_due_ += period_ * ((now - next_due_) / period_ + 1);

  // The bias walks by one sample interval per sample, so its spread grows with the samples taken.
  const double sample_s = sim::to_seconds(period_);
  const double rate = 1.0 / sample_s;
  const double gyro_sigma = params_.gyro_noise_density_rad_s_rt_hz * std::sqrt(0.5 * rate);
  const double accel_sigma = params_.accel_noise_density_m_s2_rt_hz * std::sqrt(0.5 * rate);
  const double gyro_walk = params_.gyro_bias_walk_rad_s2_rt_hz * std::sqrt(sample_s);
  const double accel_walk = params_.accel_bias_walk_m_s3_rt_hz * std::sqrt(sample_s);
  ImuSample s = ideal_imu_reading(state, acceleration, gravity_m_s2);
  s.time = now;
  // Fixed draw order: per axis, accel noise, gyro noise, accel walk, gyro walk.
  for (int k = 0; k < 3; ++k) {
    const double accel_noise = accel_sigma * noise_.normal();
    const double gyro_noise = gyro_sigma * noise_.normal();
    const double accel_step = accel_walk * noise_.normal();
    const double gyro_step = gyro_walk * noise_.normal();
    s.specific_force_m_s2[k] = std::clamp(s.specific_force_m_s2[k] + accel_bias_[k] + accel_noise,
                                          -params_.accel_range_m_s2, params_.accel_range_m_s2);
    s.angular_rate_rad_s[k] = std::clamp(s.angular_rate_rad_s[k] + gyro_bias_[k] + gyro_noise,
                                         -params_.gyro_range_rad_s, params_.gyro_range_rad_s);
    accel_bias_[k] += accel_step;
    gyro_bias_[k] += gyro_step;
  }
  ++samples_;
  return s;
}

}  // namespace mite::robots
