#pragma once
// One joint's gait: a sinusoid of joint angle over time.
#include "sim/problems.hpp"

namespace mite::robots {

struct Oscillator {
  double frequency_hz = 10.0;
  double amplitude_rad = 0.0;
  double phase_rad = 0.0;
  double offset_rad = 0.0;  // the angle the oscillation is centred on

  sim::Problems validate() const;
};

// offset + amplitude * sin(2 pi f t + phase).
double oscillator_angle(const Oscillator& oscillator, double time_s);

}  // namespace mite::robots
