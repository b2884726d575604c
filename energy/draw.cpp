#include "energy/draw.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/problems.hpp"
#include "sim/numeric_divergence.hpp"

namespace mite::energy {

namespace {

void require_valid_watts(double watts) {
  if (!std::isfinite(watts)) throw sim::NumericDivergence("a constant draw is not finite: " + sim::format_number(watts) + " W");
  if (watts < 0.0) throw std::invalid_argument("a constant draw must be >= 0 W, got " + sim::format_number(watts));
}

// energy_of_draws, but saturating at `cap` instead of throwing: the search only asks whether a
// duration delivers at least `cap`.
Femtojoules energy_of_draws_capped(std::span<const double> watts, sim::Time duration, Femtojoules cap) {
  Femtojoules total = 0;
  for (double w : watts) {
    const double fj = (w * kFemtojoulesPerWattNanosecond) * static_cast<double>(duration);
    if (fj >= static_cast<double>(cap)) return cap;
    const auto rounded = static_cast<Femtojoules>(std::round(fj));
    if (rounded >= cap - total) return cap;
    total += rounded;
  }
  return total;
}

}  // namespace

bool delivers_at_least(std::span<const double> watts, sim::Time duration, Femtojoules needed) {
  if (needed <= 0) return true;
  return energy_of_draws_capped(watts, duration, needed) >= needed;
}

Femtojoules energy_of_draw(double watts, sim::Time duration) {
  require_valid_watts(watts);
  if (duration < 0) throw std::invalid_argument("a draw's duration must be >= 0 ns");
  return round_to_femtojoules((watts * kFemtojoulesPerWattNanosecond) * static_cast<double>(duration));
}

Femtojoules energy_of_draws(std::span<const double> watts, sim::Time duration) {
  Femtojoules total = 0;
  for (double w : watts) total = checked_add(total, energy_of_draw(w, duration));
  return total;
}

std::optional<sim::Time> time_to_deliver(Femtojoules needed, std::span<const double> watts) {
  for (double w : watts) require_valid_watts(w);
  if (needed <= 0) return sim::Time{0};
  auto delivers = [&](sim::Time d) { return delivers_at_least(watts, d, needed); };

  // Bracket [lo, hi] with `lo` not delivering and `hi` delivering, then bisect. The answer is
  // defined by `delivers` alone, so the bracket only affects speed: start from the analytic
  // estimate widened by the per-draw rounding (n/2 fJ) and a generous FP margin, and fall back
  // to [0, widening hi] if that guess was wrong.
  double fj_per_ns = 0.0;
  for (double w : watts) fj_per_ns += w * kFemtojoulesPerWattNanosecond;
  if (!(fj_per_ns > 0.0)) return std::nullopt;
  const double estimate = static_cast<double>(needed) / fj_per_ns;
  const double margin =
      (static_cast<double>(watts.size()) + 1.0 + static_cast<double>(needed) * 1e-12) / fj_per_ns + 2.0;
  sim::Time lo = 0;
  sim::Time hi = sim::kTimeMax;
  if (estimate + margin < 4.0e18) {
    hi = static_cast<sim::Time>(estimate + margin);
    const double low_guess = estimate - margin;
    if (low_guess > 0.0) {
      const auto candidate = static_cast<sim::Time>(low_guess);
      if (!delivers(candidate)) lo = candidate;
    }
  }
  while (!delivers(hi)) {
    if (hi == sim::kTimeMax) return std::nullopt;
    lo = hi;
    hi = hi > sim::kTimeMax / 2 ? sim::kTimeMax : hi * 2;
  }
  while (hi - lo > 1) {
    const sim::Time mid = lo + (hi - lo) / 2;
    if (delivers(mid)) hi = mid; else lo = mid;
  }
  return hi;
}

}  // namespace mite::energy
