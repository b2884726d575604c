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

Time duration_for(std::int64_t count, double per_second) {
  if (count < 0) throw std::invalid_argument("a count of work must be >= 0");
  if (!(std::isfinite(per_second) && per_second > 0.0)) throw std::invalid_argument("a rate must be finite and > 0");
  if (count == 0) return 0;
  if (per_second == std::floor(per_second) && per_second <= 9.0e18) {
    const auto rate = static_cast<unsigned __int128>(per_second);
    const unsigned __int128 scaled = static_cast<unsigned __int128>(count) * 1'000'000'000u;
    const unsigned __int128 ns = (scaled + rate - 1) / rate;
    if (ns > static_cast<unsigned __int128>(kTimeMax)) throw std::overflow_error("duration does not fit in int64 ns");
    return static_cast<Time>(ns);
  }
  const double ns = std::ceil(static_cast<double>(count) * 1e9 / per_second);
  if (!(ns < 9.2233720368547758e18)) throw std::overflow_error("duration does not fit in int64 ns");
  return static_cast<Time>(ns);
}

std::string format_time(Time t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9f s", to_seconds(t));
  return buf;
}

}  // namespace mite::sim
