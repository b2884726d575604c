#pragma once
// Energy is booked in integer femtojoules so that every total is exactly the sum of its parts,
// whatever the order or number of charges. Joules (double) appear only at the edges: prices
// in, reports out.
#include <cstdint>

namespace mite::energy {

using Femtojoules = std::int64_t;

inline constexpr Femtojoules kFemtojoulesPerJoule = 1'000'000'000'000'000;
inline constexpr double kFemtojoulesPerPicojoule = 1e3;
inline constexpr double kFemtojoulesPerNanojoule = 1e6;
// A watt delivers 1e15 fJ per second, i.e. 1e6 fJ per nanosecond of simulated time.
inline constexpr double kFemtojoulesPerWattNanosecond = 1e6;

// Nearest femtojoule to `femtojoules` (halves away from zero, independent of the FP rounding
// mode). Throws sim::NumericDivergence for NaN and infinities, std::overflow_error for values outside int64 (+-9223 J).
Femtojoules round_to_femtojoules(double femtojoules);

// Nearest femtojoule to `joules`, with the same rules.
Femtojoules femtojoules_from_joules(double joules);

// The nearest double to `fj` * 1e-15 J (a single correctly rounded division, so
// 1'310'720'000'000 fJ gives exactly the double literal 1.31072e-3).
double joules_from_femtojoules(Femtojoules fj);

// a + b, throwing std::overflow_error instead of wrapping.
Femtojoules checked_add(Femtojoules a, Femtojoules b);

}  // namespace mite::energy
