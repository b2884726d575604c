#include "robots/oscillator.hpp"

#include <cmath>
#include <numbers>

namespace mite::robots {

sim::Problems Oscillator::validate() const {
  sim::Problems problems;
  // Above 1 kHz a 1 ms physics step cannot resolve the motion at all.
  sim::require_in(problems, "frequency_hz", frequency_hz, 0.0, 1000.0);
  sim::require_in(problems, "amplitude_rad", amplitude_rad, 0.0, std::numbers::pi);
  sim::require_in(problems, "phase_rad", phase_rad, -2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  sim::require_in(problems, "offset_rad", offset_rad, -std::numbers::pi, std::numbers::pi);
  return problems;
}

double oscillator_angle(const Oscillator& oscillator, double time_s) {
  const double cycle = 2.0 * std::numbers::pi * oscillator.frequency_hz * time_s;
  return oscillator.offset_rad + oscillator.amplitude_rad * std::sin(cycle + oscillator.phase_rad);
}

}  // namespace mite::robots
