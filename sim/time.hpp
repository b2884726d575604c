#pragma once
// Simulation time is an integer count of nanoseconds. Scheduling never uses floating point,
// so event order cannot depend on rounding; seconds appear only at the edges (config, reports).
#include <cstdint>
#include <limits>
#include <string>

namespace mite::sim {

using Time = std::int64_t;  // nanoseconds since the start of the run

inline constexpr Time kNanosecond = 1;
inline constexpr Time kMicrosecond = 1'000;
inline constexpr Time kMillisecond = 1'000'000;
inline constexpr Time kSecond = 1'000'000'000;
inline constexpr Time kTimeMax = std::numeric_limits<Time>::max();

// Nearest nanosecond to `seconds`. Throws std::out_of_range for NaN, infinities and values
// whose nanosecond count does not fit in int64 (about +-292 years).
Time from_seconds(double seconds);

inline constexpr double to_seconds(Time t) { return static_cast<double>(t) * 1e-9; }

// ns needed for `count` (>= 0) items at `per_second` (finite, > 0) items per second, rounded up to
// a whole nanosecond (exact integer arithmetic when `per_second` is a whole number): MACs on a
// processor, bits on a radio. std::invalid_argument for a negative count or a bad rate,
// std::overflow_error past int64 ns.
Time duration_for(std::int64_t count, double per_second);

// "1.250000000 s": every nanosecond shown, as in failure messages that name a time.
std::string format_time(Time t);

}  // namespace mite::sim
