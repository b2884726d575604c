#include "energy/units.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/problems.hpp"
#include "sim/numeric_divergence.hpp"

namespace mite::energy {

Femtojoules round_to_femtojoules(double femtojoules) {
  // 2^63 is exactly representable; anything at or beyond it does not fit.
  constexpr double kLimit = 9.2233720368547758e18;
  if (!std::isfinite(femtojoules)) throw sim::NumericDivergence("energy of " + sim::format_number(femtojoules) + " fJ is not finite");
  if (femtojoules >= kLimit || femtojoules <= -kLimit)
    throw std::overflow_error("energy of " + sim::format_number(femtojoules) +
                              " fJ does not fit in int64 femtojoules (|E| < 9223 J)");
  return static_cast<Femtojoules>(std::round(femtojoules));
}

Femtojoules femtojoules_from_joules(double joules) {
  return round_to_femtojoules(joules * static_cast<double>(kFemtojoulesPerJoule));
}

double joules_from_femtojoules(Femtojoules fj) {
  return static_cast<double>(fj) / static_cast<double>(kFemtojoulesPerJoule);
}

Femtojoules checked_add(Femtojoules a, Femtojoules b) {
  Femtojoules sum = 0;
  if (__builtin_add_overflow(a, b, &sum))
    throw std::overflow_error("energy total overflows int64 femtojoules (|E| < 9223 J)");
  return sum;
}

}  // namespace mite::energy
