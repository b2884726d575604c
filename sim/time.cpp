#include "sim/time.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace mite::sim {

Time from_seconds(double seconds) {
  if (!std::isfinite(seconds)) throw std::out_of_range("time is not a finite number of seconds");
  const double ns = std::nearbyint(seconds * 1e9);
  // 2^63 is exactly representable; anything at or beyond it does not fit.
  if (ns >= 9.2233720368547758e18 || ns < -9.2233720368547758e18)
    throw std::out_of_range("time of " + std::to_string(seconds) + " s does not fit in int64 nanoseconds");
  return static_cast<Time>(ns);
}

std::string format_time(Time t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9f s", to_seconds(t));
  return buf;
}

}  // namespace mite::sim
