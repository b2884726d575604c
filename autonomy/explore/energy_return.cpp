#include "autonomy/explore/energy_return.hpp"

#include <algorithm>

namespace mite::explore {

double EnergyPerMetre::value_j_per_m() const { return distance_m > 0 ? energy_j / distance_m : 0.0; }

bool should_return(double distance_home_m, const EnergyPerMetre& measured, double energy_left_j,
                   const ReturnParams& params) {
  const double per_metre = std::max(measured.value_j_per_m(), params.min_energy_per_m_j);
  return (1.0 + params.margin) * distance_home_m * per_metre >= energy_left_j;
}

}  // namespace mite::explore
