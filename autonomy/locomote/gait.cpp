#include "autonomy/locomote/gait.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mite::locomote {

sim::Problems GaitParameters::validate() const {
  sim::Problems problems;
  sim::require_positive(problems, "frequency_hz", frequency_hz);
  sim::require_non_negative(problems, "swing_amplitude_rad", swing_amplitude_rad);
  sim::require_non_negative(problems, "lift_amplitude_rad", lift_amplitude_rad);
  sim::require_finite(problems, "swing_offset_rad", swing_offset_rad);
  sim::require_finite(problems, "lift_offset_rad", lift_offset_rad);
  sim::require_finite(problems, "lift_lead_rad", lift_lead_rad);
  if (swing_phases_rad.empty()) problems.push_back("swing_phases_rad: expected one phase per leg, got none");
  for (std::size_t i = 0; i < swing_phases_rad.size(); ++i)
    sim::require_finite(problems, "swing_phases_rad/" + std::to_string(i), swing_phases_rad[i]);
  return problems;
}

std::vector<double> trot_phases(int legs) {
  std::vector<double> phases;
  for (int leg = 0; leg < legs; ++leg) {
    const int pair = leg / 2, side = leg % 2;
    phases.push_back((pair + side) % 2 == 0 ? 0.0 : std::numbers::pi);
  }
  return phases;
}

GaitParameters trot_gait_parameters(int legs) {
  GaitParameters gait;
  gait.swing_phases_rad = trot_phases(legs);
  return gait;
}

Eigen::VectorXd joint_targets(const GaitParameters& gait, double time_s) {
  Eigen::VectorXd targets(2 * gait.legs());
  const double cycle = 2.0 * std::numbers::pi * gait.frequency_hz * time_s;
  for (int leg = 0; leg < gait.legs(); ++leg) {
    const double phase = gait.swing_phases_rad[static_cast<std::size_t>(leg)];
    targets(2 * leg) = gait.swing_offset_rad + gait.swing_amplitude_rad * std::sin(cycle + phase);
    targets(2 * leg + 1) = gait.lift_offset_rad + gait.lift_amplitude_rad * std::sin(cycle + phase + gait.lift_lead_rad);
  }
  return targets;
}

sim::Problems GaitSearchSpace::validate() const {
  sim::Problems problems;
  sim::require_at_least(problems, "legs", legs, 1);
  sim::require_ordered(problems, "min_frequency_hz", min_frequency_hz, "max_frequency_hz", max_frequency_hz);
  if (min_frequency_hz <= 0.0) sim::require_positive(problems, "min_frequency_hz", min_frequency_hz);
  sim::require_ordered(problems, "min_swing_amplitude_rad", min_swing_amplitude_rad, "max_swing_amplitude_rad",
                  max_swing_amplitude_rad);
  if (min_swing_amplitude_rad < 0.0) sim::require_non_negative(problems, "min_swing_amplitude_rad", min_swing_amplitude_rad);
  sim::require_ordered(problems, "min_lift_amplitude_rad", min_lift_amplitude_rad, "max_lift_amplitude_rad",
                  max_lift_amplitude_rad);
  if (min_lift_amplitude_rad < 0.0) sim::require_non_negative(problems, "min_lift_amplitude_rad", min_lift_amplitude_rad);
  sim::require_ordered(problems, "min_swing_offset_rad", min_swing_offset_rad, "max_swing_offset_rad", max_swing_offset_rad);
  sim::require_ordered(problems, "min_lift_offset_rad", min_lift_offset_rad, "max_lift_offset_rad", max_lift_offset_rad);
  sim::require_ordered(problems, "min_lift_lead_rad", min_lift_lead_rad, "max_lift_lead_rad", max_lift_lead_rad);
  if (search_phases && legs > 1) sim::require_ordered(problems, "min_phase_rad", min_phase_rad, "max_phase_rad", max_phase_rad);
  return problems;
}

Box GaitSearchSpace::bounds() const {
  sim::throw_if_any(validate(), "GaitSearchSpace");
  const Eigen::Index d = dimensions();
  Box box{Eigen::VectorXd(d), Eigen::VectorXd(d)};
  box.lower.head(6) << min_frequency_hz, min_swing_amplitude_rad, min_lift_amplitude_rad, min_swing_offset_rad,
      min_lift_offset_rad, min_lift_lead_rad;
  box.upper.head(6) << max_frequency_hz, max_swing_amplitude_rad, max_lift_amplitude_rad, max_swing_offset_rad,
      max_lift_offset_rad, max_lift_lead_rad;
  box.lower.tail(d - 6).setConstant(min_phase_rad);
  box.upper.tail(d - 6).setConstant(max_phase_rad);
  return box;
}

Eigen::VectorXd GaitSearchSpace::to_vector(const GaitParameters& gait) const {
  if (gait.legs() != legs)
    throw std::invalid_argument("GaitSearchSpace::to_vector: gait has " + std::to_string(gait.legs()) +
                                " legs, the space " + std::to_string(legs));
  if (search_phases && gait.swing_phases_rad.front() != 0.0)
    throw std::invalid_argument("GaitSearchSpace::to_vector: leg 0 must have swing phase 0");
  if (!search_phases && gait.swing_phases_rad != trot_phases(legs))
    throw std::invalid_argument("GaitSearchSpace::to_vector: phases are not searched, so they must be the trot's");
  Eigen::VectorXd v(dimensions());
  v.head(6) << gait.frequency_hz, gait.swing_amplitude_rad, gait.lift_amplitude_rad, gait.swing_offset_rad,
      gait.lift_offset_rad, gait.lift_lead_rad;
  if (search_phases)
    for (int leg = 1; leg < legs; ++leg) v(5 + leg) = gait.swing_phases_rad[static_cast<std::size_t>(leg)];
  return v;
}

GaitParameters GaitSearchSpace::from_vector(const Eigen::VectorXd& parameters) const {
  if (parameters.size() != dimensions())
    throw std::invalid_argument("GaitSearchSpace::from_vector: expected " + std::to_string(dimensions()) +
                                " parameters, got " + std::to_string(parameters.size()));
  GaitParameters gait;
  gait.frequency_hz = parameters(0);
  gait.swing_amplitude_rad = parameters(1);
  gait.lift_amplitude_rad = parameters(2);
  gait.swing_offset_rad = parameters(3);
  gait.lift_offset_rad = parameters(4);
  gait.lift_lead_rad = parameters(5);
  if (search_phases) {
    gait.swing_phases_rad.assign(static_cast<std::size_t>(legs), 0.0);
    for (int leg = 1; leg < legs; ++leg) gait.swing_phases_rad[static_cast<std::size_t>(leg)] = parameters(5 + leg);
  } else {
    gait.swing_phases_rad = trot_phases(legs);
  }
  return gait;
}

}  // namespace mite::locomote
