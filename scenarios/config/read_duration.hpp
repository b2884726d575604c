#pragma once
// A duration key in seconds (/duration_s, /physics/dt_s, /outputs/*_interval_s), read as the
// run's integer nanoseconds.
#include <string>

#include "scenarios/config/json_reader.hpp"
#include "sim/time.hpp"

namespace mite::scenarios {

// `required`: no fallback; a missing key is a problem.
inline sim::Time read_duration(ObjectReader& o, const std::string& key, double fallback_s, Range range, bool required) {
  const double seconds = required ? o.required_number(key, range) : o.number(key, fallback_s, range);
  return sim::from_seconds(seconds);
}

}  // namespace mite::scenarios
