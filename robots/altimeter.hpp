#pragma once
// A downward range sensor (a time-of-flight altimeter such as ST's VL53L1X): on a fixed rate it
// measures the distance from the body's origin along the body's -z axis to the first static
// surface (the floor or an obstacle's top), with white Gaussian noise. The world casts the ray
// (sim::World::ray_distance); this device adds the rate, the noise and the range limits. A
// reading is charged per reading by energy/ (Unit::range_reading): the sensor fires whether or
// not it sees a surface in range.
#include <optional>

#include "sim/problems.hpp"
#include "sim/random.hpp"
#include "sim/time.hpp"

namespace mite::robots {

struct AltimeterParams {
  double rate_hz = 50.0;         // VL53L1X: up to 50 Hz in short distance mode (20 ms timing budget)
  double noise_sigma_m = 0.005;  // assumption: the datasheet's ranging standard deviation is a few mm indoors
  double min_range_m = 0.04;     // VL53L1X: 4 cm
  double max_range_m = 1.3;      // VL53L1X short distance mode: 1.3 m
  sim::Problems validate() const;  // fields rate_hz (0, 1000], noise_sigma_m [0, 1], min_range_m >= 0, max_range_m > min_range_m
};

struct AltimeterReading {
  sim::Time time = 0;
  // The measured range; none when the true range lies outside [min_range_m, max_range_m] (the
  // sensor reports no target).
  std::optional<double> range_m;
};

// Reading interval in whole nanoseconds: round(1e9 / rate_hz).
sim::Time altimeter_period(const AltimeterParams& params);

class Altimeter {
 public:
  // Draws from `noise` only (e.g. RandomStream(seed, "robot/scout/altimeter")). Throws
  // std::invalid_argument with the problems of params.validate().
  Altimeter(const AltimeterParams& params, sim::RandomStream noise);
  // Whether a reading is due at `now` (due at 0, period, 2 period, ...).
  bool due(sim::Time now) const { return now >= next_due_; }
  // Takes the reading due at `now`; `true_range_m` is the ray's length to the first surface
  // (none: nothing within reach). One normal is drawn per reading, in range or not, so the
  // stream's use does not depend on the geometry. Readings skipped entirely are dropped.
  AltimeterReading read(sim::Time now, std::optional<double> true_range_m);

  const AltimeterParams& params() const { return params_; }
  std::int64_t readings() const { return readings_; }

 private:
  AltimeterParams params_;
  sim::RandomStream noise_;
  sim::Time period_;
  sim::Time next_due_ = 0;
  std::int64_t readings_ = 0;
};

}  // namespace mite::robots
