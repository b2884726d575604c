#pragma once
// An accelerometer + gyroscope of the MPU-9250 class, sampled from a body's state.
//
// Readings are in the body frame (the IMU's axes are the body's, at its centre of mass):
//   accelerometer = R^T (a - g) + accel bias + white noise   (specific force; at rest on the
//                   ground it reads +9.81 on z)
//   gyroscope     = R^T omega   + gyro bias  + white noise
// clamped to the full-scale range. a is the body's world acceleration, taken as the change of
// linear velocity between the last two observations (one physics step apart when the runner
// observes every step), so contact impulses show up as they would after an anti-alias filter.
//
// Noise discretisation: a white noise of density N (unit/sqrt(Hz)) seen through the ideal
// anti-alias filter at the Nyquist frequency has, per sample at rate f, standard deviation
// sigma = N sqrt(f / 2). Biases walk: b[k+1] = b[k] + Nb sqrt(1 / f) w[k], w standard normal
// (Nb in unit/s/sqrt(Hz)), so after time T a bias has spread Nb sqrt(T).
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "sim/problems.hpp"
#include "sim/random.hpp"
#include "sim/time.hpp"
#include "sim/world.hpp"

namespace mite::robots {

struct ImuParams {
  double rate_hz = 500.0;  // output data rate; assumption (the MPU-9250 allows up to 8 kHz gyro)
  double gyro_noise_density_rad_s_rt_hz = 0.01 * 0.017453292519943295;  // datasheet: 0.01 deg/s/rtHz
  double accel_noise_density_m_s2_rt_hz = 300e-6 * 9.80665;             // datasheet: 300 ug/rtHz
  double gyro_bias_walk_rad_s2_rt_hz = 1.9393e-5;  // assumption (EuRoC ADIS16448 value)
  double accel_bias_walk_m_s3_rt_hz = 3.0e-3;      // assumption (EuRoC ADIS16448 value)
  double gyro_range_rad_s = 2000.0 * 0.017453292519943295;  // datasheet: +-2000 deg/s full scale
  double accel_range_m_s2 = 16.0 * 9.80665;                 // datasheet: +-16 g full scale

  sim::Problems validate() const;
};

struct ImuSample {
  sim::Time time = 0;
  Eigen::Vector3d specific_force_m_s2 = Eigen::Vector3d::Zero();  // accelerometer, body frame
  Eigen::Vector3d angular_rate_rad_s = Eigen::Vector3d::Zero();   // gyroscope, body frame
};

// Noise-free, bias-free readings of a body with `state` and world acceleration `acceleration`.
ImuSample ideal_imu_reading(const sim::BodyState& state, const Eigen::Vector3d& acceleration_m_s2,
                            const Eigen::Vector3d& gravity_m_s2);

// Sample interval in whole nanoseconds: round(1e9 / rate_hz).
sim::Time imu_period(const ImuParams& params);

class Imu {
 public:
  // Draws from `noise` only (e.g. RandomStream(seed, "robot/0/imu")). Biases start at zero.
  // Throws std::invalid_argument with the problems of params.validate().
  Imu(const ImuParams& params, sim::RandomStream noise);

  // Records the body's state at `now` (call after every physics step, `now` increasing) and
  // returns a sample when one is due: samples are due at 0, period, 2 period, ...; a due time
  // between two observations is served at the next one, and due times skipped entirely are
  // dropped (one sample per observation at most).
  std::optional<ImuSample> observe(sim::Time now, const sim::BodyState& state, const Eigen::Vector3d& gravity_m_s2);

  const ImuParams& params() const { return params_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  std::int64_t samples_taken() const { return samples_; }

 private:
  ImuParams params_;
  sim::RandomStream noise_;
  sim::Time period_;
  sim::Time next_due_ = 0;
  std::optional<std::pair<sim::Time, Eigen::Vector3d>> previous_velocity_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  std::int64_t samples_ = 0;
};

}  // namespace mite::robots
