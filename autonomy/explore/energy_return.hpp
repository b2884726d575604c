#pragma once
// Energy-aware return: go home while the battery still covers the way back. The energy per metre
// is the robot's own measurement (its ledger's spend over the distance it travelled), so a robot
// that spends more on compute or radio per metre turns back sooner.
#include "sim/op_counts.hpp"

namespace mite::explore {

struct ReturnParams {
  double margin = 0.3;              // predicted need is (1 + margin) times the estimate
  double min_energy_per_m_j = 0.0;  // floor on the estimate (before the robot has moved much)
};

struct EnergyPerMetre {
  double energy_j = 0;    // spent so far
  double distance_m = 0;  // travelled so far
  double value_j_per_m() const;  // energy_j / distance_m; 0 before any distance
};

// true when (1 + margin) * distance_home_m * max(measured, min_energy_per_m_j) >= energy_left_j
bool should_return(double distance_home_m, const EnergyPerMetre&, double energy_left_j, const ReturnParams&);

// What one should_return (with value_j_per_m) costs, for the caller to charge: a division, the
// max, two products, the sum 1 + margin; 2 comparisons (max and the test).
inline constexpr sim::OpCounts kShouldReturnOps{.elementwise_ops = 4, .comparisons = 2};

}  // namespace mite::explore
