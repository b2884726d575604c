#include "sim/normal_ziggurat.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "sim/normal_ziggurat_tables.hpp"

namespace mite::sim {

namespace {

using ziggurat::kF;
using ziggurat::kLayers;
using ziggurat::kR;
using ziggurat::kX;

// How one next_u64() is split. xoshiro256** gives full-quality bits in every position (unlike
// xoshiro256+, whose low bits are weak), and disjoint bit fields of one output are independent,
// so a single draw carries the layer, the sign and the uniform:
//   bits 0..7   the layer, 0..255: 256 = 2^8 layers, so masking is exactly uniform (no modulo
//               bias) and no bit is wasted;
//   bit  8      the sign: each half-normal is drawn once, then mirrored;
//   bits 9..10  unused;
//   bits 11..63 the 53-bit uniform u = k / 2^53 in [0, 1), the same bits uniform01() takes: 53
//               is all a double's significand can hold with uniform spacing on [0, 1).
// Marsaglia & Tsang's original took the layer from the low bits of the same 32-bit word it
// scaled to x, which Doornik (2005) showed correlates the two; disjoint fields do not.
constexpr int kLayerBits = 8;
static_assert(kLayers == 1 << kLayerBits, "the layer index is a whole bit field");
constexpr std::uint64_t kLayerMask = kLayers - 1;
constexpr int kSignBit = 8;
constexpr int kUniformShift = 11;  // 64 - 53
constexpr double kUniformScale = 0x1.0p-53;

// x[i] * 2^-53, so that x = k * kScaledX[i] equals u * x[i] rounded once (scaling by a power
// of two is exact): the fast path's single multiply.
constexpr std::array<double, kLayers> kScaledX = [] {
  std::array<double, kLayers> scaled{};
  for (int i = 0; i < kLayers; ++i) scaled[i] = kX[i] * kUniformScale;
  return scaled;
}();

// Uniform in (0, 1], for std::log.
inline double uniform_open_closed(RandomStream& stream) {
  return static_cast<double>((stream.next_u64() >> kUniformShift) + 1) * kUniformScale;
}

// The half-normal beyond R (Marsaglia 1964, as in Marsaglia & Tsang 2000): t ~ Exp(R) has
// density proportional to exp(-R t); accepting it with probability exp(-t^2 / 2) leaves
// exp(-(R + t)^2 / 2) up to a constant. A try is accepted with probability 0.938 for this R.
double tail(RandomStream& stream) {
  for (;;) {
    const double t = -std::log(uniform_open_closed(stream)) / kR;
    const double e = -std::log(uniform_open_closed(stream));
    if (e + e > t * t) return kR + t;
  }
}

// The 1.5 % of draws whose x lies beyond the layer's core [0, x[i+1]). Returns the accepted
// half-normal magnitude (>= 0), or kRejected: draw afresh. Out of line, to keep the loop small.
constexpr double kRejected = -1.0;
[[gnu::noinline]] double edge(RandomStream& stream, std::uint64_t layer, double x) {
  if (layer == 0) return tail(stream);  // the base layer beyond R stands for the tail's area
  // The wedge [x[i+1], x[i]) x [f(x[i]), f(x[i+1])]: a uniform height y there, accepted below
  // the curve. The curve lies inside the wedge, so this is exact (no approximation of f).
  const double u = static_cast<double>(stream.next_u64() >> kUniformShift) * kUniformScale;
  const double y = kF[layer] + u * (kF[layer + 1] - kF[layer]);
  return y < std::exp(-0.5 * x * x) ? x : kRejected;
}

}  // namespace

void fill_normal_ziggurat(RandomStream& stream, std::span<double> out) {
  // The loop draws from a local copy whose address never escapes, so the compiler keeps the
  // generator's four words in registers instead of loading and storing them every value; the
  // rare path hands the state back to `stream` and takes it again afterwards. Same values,
  // same order, as drawing from `stream` directly.
  RandomStream local = stream;
  for (double& value : out) {
    for (;;) {
      const std::uint64_t bits = local.next_u64();
      const std::uint64_t layer = bits & kLayerMask;
      const std::uint64_t sign = ((bits >> kSignBit) & 1) << 63;
      double x = static_cast<double>(bits >> kUniformShift) * kScaledX[layer];
      // Inside the layer's core rectangle, which lies wholly under the curve: accept. The top
      // layer has no core (x[N] = 0) and always takes the wedge test.
      if (!(x < kX[layer + 1])) {
        stream = local;
        x = edge(stream, layer, x);
        local = stream;
        if (x == kRejected) continue;
      }
      value = std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) | sign);
      break;
    }
  }
  stream = local;
}

}  // namespace mite::sim
