#pragma once
// A parametric walking gait for a legged robot whose legs each have a swing (fore/aft) and a lift
// joint driven by sinusoids, as robots/walker does: all legs share frequency, amplitudes, offsets
// and the lift-leads-swing phase; each leg has its own swing phase. Bayesian optimisation
// searches it as a vector inside GaitSearchSpace; the scenario layer turns it into the walker's
// per-joint oscillators (same formula: offset + amplitude * sin(2 pi f t + phase)).
#include <Eigen/Dense>
#include <numbers>
#include <vector>

#include "autonomy/locomote/box.hpp"
#include "sim/problems.hpp"

namespace mite::locomote {

struct GaitParameters {
  double frequency_hz = 10.0;
  double swing_amplitude_rad = 0.3;
  double lift_amplitude_rad = 0.25;
  double swing_offset_rad = 0.0;
  double lift_offset_rad = 0.25;                     // = lift amplitude: the lift never crosses 0
  double lift_lead_rad = 0.5 * std::numbers::pi;     // lift phase minus swing phase, every leg
  std::vector<double> swing_phases_rad;              // one per leg

  int legs() const { return static_cast<int>(swing_phases_rad.size()); }
  sim::Problems validate() const;
};

// The trot robots/walker starts with: legs numbered pair * 2 + side, diagonal legs in phase,
// neighbours half a cycle apart.
std::vector<double> trot_phases(int legs);
GaitParameters trot_gait_parameters(int legs);

// Joint targets at `time_s`, radians, in the walker's order: swing, lift of leg 0, then leg 1, ...
Eigen::VectorXd joint_targets(const GaitParameters& gait, double time_s);

// Bounds of the searched gait parameters. Vector order: frequency, swing amplitude, lift
// amplitude, swing offset, lift offset, lift lead, then (with search_phases) the swing phases of
// legs 1..L-1, leg 0 staying at phase 0. Without search_phases the legs keep trot_phases(legs).
struct GaitSearchSpace {
  int legs = 4;
  bool search_phases = false;
  double min_frequency_hz = 1.0;
  double max_frequency_hz = 20.0;
  double min_swing_amplitude_rad = 0.05;
  double max_swing_amplitude_rad = 0.6;
  double min_lift_amplitude_rad = 0.05;
  double max_lift_amplitude_rad = 0.5;
  double min_swing_offset_rad = -0.3;
  double max_swing_offset_rad = 0.3;
  double min_lift_offset_rad = 0.0;
  double max_lift_offset_rad = 0.5;
  double min_lift_lead_rad = 0.0;
  double max_lift_lead_rad = 2.0 * std::numbers::pi;
  double min_phase_rad = 0.0;
  double max_phase_rad = 2.0 * std::numbers::pi;

  sim::Problems validate() const;
  Eigen::Index dimensions() const { return 6 + (search_phases ? legs - 1 : 0); }
  Box bounds() const;
  // Throws std::invalid_argument if the gait has another leg count, or (without search_phases)
  // phases other than the trot's, which the vector could not carry.
  Eigen::VectorXd to_vector(const GaitParameters& gait) const;
  // Throws std::invalid_argument if the vector has the wrong size.
  GaitParameters from_vector(const Eigen::VectorXd& parameters) const;
};

}  // namespace mite::locomote
