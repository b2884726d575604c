#pragma once
// Standard normals by the ziggurat method (Marsaglia & Tsang 2000, "The Ziggurat Method for
// Generating Random Variables", with 53-bit uniforms as in Doornik 2005), for consumers that
// draw many normals at a time (a camera's per-pixel noise: 16384 per 128x128 frame).
//
// 98.5 % of draws cost one next_u64(), one integer-to-double conversion, one multiply and
// one compare; the rest take a wedge test (std::exp) or the tail (std::log). The layer tables
// are constants (sim/normal_ziggurat_tables.hpp, generated once by
// sim/normal_ziggurat_tables.py), so nothing about them depends on the machine's libm. The rare
// paths do call std::exp / std::log, as RandomStream::normal() already calls std::log on every
// draw, so this adds no platform dependence the polar method does not already have.
#include <span>

#include "sim/random.hpp"

namespace mite::sim {

// Fills `out` with independent standard normals drawn from `stream`'s next_u64() alone.
// Deterministic: the same stream state gives the same values, and `out` is filled in order, so
// filling n values and then m gives the same values as filling n + m at once.
//
// The values are NOT those of RandomStream::normal() / fill_normal() (a different method); a
// consumer switching from one to the other changes its draws (and any golden hash behind them).
// The stream's pending polar-method spare normal (after an odd number of normal() calls) is
// neither used nor discarded: the next normal() still returns it.
void fill_normal_ziggurat(RandomStream& stream, std::span<double> out);

}  // namespace mite::sim
