#include "robots/altimeter.hpp"

#include <algorithm>
#include <cmath>

namespace mite::robots {

sim::Problems AltimeterParams::validate() const {
  sim::Problems problems;
  sim::require_in(problems, "rate_hz", rate_hz, 1e-3, 1000.0);
  sim::require_in(problems, "noise_sigma_m", noise_sigma_m, 0.0, 1.0);
  sim::require_non_negative(problems, "min_range_m", min_range_m);
  sim::require_above(problems, "max_range_m", max_range_m, min_range_m);
  return problems;
}

sim::Time altimeter_period(const AltimeterParams& params) {
  return std::max<sim::Time>(1, sim::from_seconds(1.0 / params.rate_hz));
}

Altimeter::Altimeter(const AltimeterParams& params, sim::RandomStream noise) : params_(params), noise_(std::move(noise)), period_(0) {
  sim::throw_if_any(params.validate(), "altimeter");
  period_ = altimeter_period(params);
}

AltimeterReading Altimeter::read(sim::Time now, std::optional<double> true_range_m) {
  AltimeterReading r;
  r.time = now;
  const double noise = params_.noise_sigma_m * noise_.normal();
  if (true_range_m && *true_range_m >= params_.min_range_m && *true_range_m <= params_.max_range_m) r.range_m = *true_range_m + noise;
  ++readings_;
  next_due_ = (now / period_ + 1) * period_;
  return r;
}

}  // namespace mite::robots
