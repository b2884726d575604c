#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sim/normal_ziggurat.hpp"
#include "sim/normal_ziggurat_tables.hpp"
#include "sim/random.hpp"

using namespace mite::sim;
namespace zig = mite::sim::ziggurat;

namespace {

constexpr int kN = zig::kLayers;

// Distance in units in the last place between two finite doubles of the same sign.
std::int64_t ulps(double a, double b) {
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}

long double f(long double x) { return std::exp(-x * x / 2); }

long double tail_area(long double r) {
  return std::sqrt(std::numbers::pi_v<long double> / 2) * std::erfc(r / std::numbers::sqrt2_v<long double>);
}

long double layer_area(long double r) { return r * f(r) + tail_area(r); }

// The ziggurat's x[1..N-1] for R = r, by the recursion f(x[i+1]) = f(x[i]) + V / x[i]; empty if
// the recursion runs over the top (f >= 1) before the last layer, which means r is too small.
std::vector<long double> recursion(long double r) {
  const long double v = layer_area(r);
  std::vector<long double> x{r};
  for (int i = 1; i < kN - 1; ++i) {
    const long double a = f(x.back()) + v / x.back();
    if (a >= 1) return {};
    x.push_back(std::sqrt(-2 * std::log(a)));
  }
  return x;
}

// f(x[N-1]) + V / x[N-1] - 1: zero when the top layer closes exactly at the curve's peak.
long double top_residual(long double r) {
  const std::vector<long double> x = recursion(r);
  if (x.empty()) return 1;
  return f(x.back()) + layer_area(r) / x.back() - 1;
}

// R solved afresh in long double (64-bit significand), independent of the generator script.
long double solve_r() {
  long double lo = 3, hi = 4;
  for (int i = 0; i < 200; ++i) {
    const long double mid = (lo + hi) / 2;
    if (mid == lo || mid == hi) break;
    (top_residual(mid) > 0 ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

std::vector<double> draws(std::uint64_t seed, const char* name, std::size_t n) {
  RandomStream stream(seed, name);
  std::vector<double> out(n);
  fill_normal_ziggurat(stream, out);
  return out;
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

}  // namespace

// The embedded hex-float tables against a recomputation in long double: R by bisection, the
// layers by the recursion, f by std::exp. The generator rounded 60-digit values once, so each
// entry should be within an ulp or two of the long double values rounded to double.
TEST(NormalZiggurat, TablesMatchALongDoubleRecomputation) {
  const long double r = solve_r();
  EXPECT_LE(ulps(static_cast<double>(r), zig::kR), 2);
  EXPECT_LE(ulps(static_cast<double>(layer_area(r)), zig::kV), 2);
  const std::vector<long double> x = recursion(r);
  ASSERT_EQ(x.size(), static_cast<std::size_t>(kN - 1));
  EXPECT_LE(ulps(static_cast<double>(layer_area(r) / f(r)), zig::kX[0]), 2);
  EXPECT_LE(ulps(static_cast<double>(f(layer_area(r) / f(r))), zig::kF[0]), 2);
  std::int64_t worst_x = 0, worst_f = 0;
  for (int i = 1; i < kN; ++i) {
    const long double xi = x[static_cast<std::size_t>(i - 1)];
    worst_x = std::max(worst_x, ulps(static_cast<double>(xi), zig::kX[i]));
    worst_f = std::max(worst_f, ulps(static_cast<double>(f(xi)), zig::kF[i]));
  }
  EXPECT_LE(worst_x, 2);
  EXPECT_LE(worst_f, 2);
  EXPECT_EQ(zig::kX[kN], 0.0);
  EXPECT_EQ(zig::kF[kN], 1.0);
}

// The identities that define the table, evaluated on the embedded doubles themselves.
TEST(NormalZiggurat, TableIdentities) {
  // Marsaglia & Tsang's published values for 256 layers: r = 3.6541528853610088,
  // v = 0.00492867323399 (their v's last digits are rounded; ours is 0.0049286732339746553).
  EXPECT_NEAR(zig::kR, 3.6541528853610088, 1e-15);
  EXPECT_NEAR(zig::kV, 0.00492867323399, 1e-13);
  EXPECT_EQ(zig::kX[1], zig::kR);
  const long double v = zig::kV;
  // The base layer: rectangle to R plus the tail, and x[0] is the width of a rectangle of
  // that area at height f(R).
  EXPECT_NEAR(static_cast<double>((zig::kR * static_cast<long double>(zig::kF[1]) + tail_area(zig::kR)) / v), 1.0, 1e-14);
  EXPECT_NEAR(static_cast<double>(zig::kX[0] * static_cast<long double>(zig::kF[1]) / v), 1.0, 1e-14);
  // Every other layer, the top one included (f(x[N]) = 1), has area V. The difference of two
  // f values each rounded to double makes this good to about 1e-13 relative, not 1e-16.
  double worst = 0;
  for (int i = 1; i < kN; ++i) {
    const long double area = zig::kX[i] * (static_cast<long double>(zig::kF[i + 1]) - zig::kF[i]);
    worst = std::max(worst, std::abs(static_cast<double>(area / v) - 1.0));
  }
  EXPECT_LT(worst, 1e-12);
  for (int i = 0; i < kN; ++i) {
    EXPECT_GT(zig::kX[i], zig::kX[i + 1]) << i;
    EXPECT_LT(zig::kF[i], zig::kF[i + 1]) << i;
  }
}

// Mean, variance, skewness and excess kurtosis of 2e6 draws, each within 5 of its standard
// error for a normal sample (1/sqrt(n), sqrt(2/n), sqrt(6/n), sqrt(24/n)).
TEST(NormalZiggurat, MomentsAreThoseOfAStandardNormal) {
  const std::size_t n = 2'000'000;
  const std::vector<double> x = draws(11, "test/ziggurat/moments", n);
  double sum = 0;
  for (double v : x) sum += v;
  const double mean = sum / static_cast<double>(n);
  double m2 = 0, m3 = 0, m4 = 0;
  for (double v : x) {
    const double d = v - mean, d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  m2 /= static_cast<double>(n);
  m3 /= static_cast<double>(n);
  m4 /= static_cast<double>(n);
  const double skewness = m3 / std::pow(m2, 1.5), excess_kurtosis = m4 / (m2 * m2) - 3.0;
  const double dn = static_cast<double>(n);
  EXPECT_NEAR(mean, 0.0, 5 * std::sqrt(1 / dn));
  EXPECT_NEAR(m2, 1.0, 5 * std::sqrt(2 / dn));
  EXPECT_NEAR(skewness, 0.0, 5 * std::sqrt(6 / dn));
  EXPECT_NEAR(excess_kurtosis, 0.0, 5 * std::sqrt(24 / dn));
}

// Kolmogorov-Smirnov against the normal CDF over 1e5 draws. The critical value at alpha = 1e-3
// is sqrt(ln(2 / alpha) / 2) / sqrt(n) = 1.9495 / sqrt(n) = 0.00616 (asymptotic). Checked by
// hand, not committed: this sampler scaled by 1.05 gives D = 0.0128 here and fails; the
// unscaled one gives D = 0.0022.
TEST(NormalZiggurat, KolmogorovSmirnovAgainstTheNormalCdf) {
  const std::size_t n = 100'000;
  std::vector<double> x = draws(12, "test/ziggurat/ks", n);
  std::sort(x.begin(), x.end());
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double cdf = normal_cdf(x[i]);
    d = std::max({d, static_cast<double>(i + 1) / static_cast<double>(n) - cdf,
                  cdf - static_cast<double>(i) / static_cast<double>(n)});
  }
  const double critical = std::sqrt(std::log(2 / 1e-3) / 2) / std::sqrt(static_cast<double>(n));
  EXPECT_LT(d, critical) << "D = " << d;
}

// P(|x| > t) for t = 1, 2, 3, R (exactly the draws that take the tail path), 4, and P(x > 0),
// over 4e6 draws, each within 5 binomial standard errors. Expected tail counts: 1032 beyond R,
// 253 beyond 4.
TEST(NormalZiggurat, TailFrequenciesMatchTheNormal) {
  const std::size_t n = 4'000'000;
  const std::vector<double> x = draws(13, "test/ziggurat/tails", n);
  const double dn = static_cast<double>(n);
  for (const double t : {1.0, 2.0, 3.0, zig::kR, 4.0}) {
    const double p = std::erfc(t / std::numbers::sqrt2);
    const auto count = std::count_if(x.begin(), x.end(), [t](double v) { return std::abs(v) > t; });
    EXPECT_NEAR(static_cast<double>(count) / dn, p, 5 * std::sqrt(p * (1 - p) / dn)) << "t = " << t;
  }
  const auto positive = std::count_if(x.begin(), x.end(), [](double v) { return v > 0; });
  EXPECT_NEAR(static_cast<double>(positive) / dn, 0.5, 5 * std::sqrt(0.25 / dn));
  EXPECT_TRUE(std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); }));
}

TEST(NormalZiggurat, SameSeedAndNameGiveTheSameValues) {
  const std::vector<double> a = draws(42, "robot/0/camera/noise", 20000);
  const std::vector<double> b = draws(42, "robot/0/camera/noise", 20000);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << i;
  EXPECT_NE(a, draws(42, "robot/1/camera/noise", 20000));
  EXPECT_NE(a, draws(43, "robot/0/camera/noise", 20000));
}

// A regression pin on the exact bits (FNV-1a over the values' bit patterns): a change of the
// method, the bit layout or the tables changes it, and with it any golden hash that uses the
// sampler. Change it only in a commit that says why.
TEST(NormalZiggurat, KnownValuesArePinned) {
  const std::vector<double> x = draws(0, "", 4096);
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (double v : x) {
    h ^= std::bit_cast<std::uint64_t>(v);
    h *= 0x100000001B3ull;
  }
  EXPECT_EQ(h, 0xfd58db4c2c19951eull) << std::hex << h;
}

// Filling in pieces of odd and even sizes gives the same values as one fill of the total.
TEST(NormalZiggurat, OddAndEvenCountsContinueTheSameSequence) {
  const std::vector<double> whole = draws(5, "test/ziggurat/chunks", 1 + 2 + 7 + 8 + 16384 + 3);
  RandomStream stream(5, "test/ziggurat/chunks");
  std::vector<double> pieces;
  for (const std::size_t size : {1u, 2u, 7u, 8u, 16384u, 3u}) {
    std::vector<double> part(size);
    fill_normal_ziggurat(stream, part);
    pieces.insert(pieces.end(), part.begin(), part.end());
  }
  EXPECT_EQ(pieces, whole);
}

TEST(NormalZiggurat, EmptySpanDrawsNothing) {
  RandomStream stream(9, "test/ziggurat/empty"), untouched(9, "test/ziggurat/empty");
  fill_normal_ziggurat(stream, std::span<double>());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(stream.next_u64(), untouched.next_u64());
}

// The fast path takes layer, sign and uniform from disjoint bit fields of one next_u64() (see
// sim/normal_ziggurat.cpp); check that against the raw bits wherever the fast path applies.
TEST(NormalZiggurat, FastPathUsesTheDocumentedBitFields) {
  RandomStream stream(21, "test/ziggurat/bits");
  int fast = 0;
  for (int i = 0; i < 10000; ++i) {
    RandomStream probe = stream;
    const std::uint64_t bits = probe.next_u64();
    const auto layer = static_cast<std::size_t>(bits & 0xFF);
    const double magnitude = static_cast<double>(bits >> 11) * 0x1.0p-53 * zig::kX[layer];
    double value = 0;
    fill_normal_ziggurat(stream, std::span<double>(&value, 1));
    if (magnitude < zig::kX[layer + 1]) {
      ++fast;
      EXPECT_EQ(value, ((bits >> 8) & 1) ? -magnitude : magnitude) << i;
      EXPECT_EQ(std::signbit(value), ((bits >> 8) & 1) == 1) << i;
      EXPECT_EQ(RandomStream(probe).next_u64(), RandomStream(stream).next_u64()) << "one draw consumed, " << i;
    }
  }
  EXPECT_GT(fast, 9750);  // expected 9851 (98.5 %, the mean of x[i+1] / x[i]), sd 12
}

// The ziggurat leaves the polar method's state alone: a pending spare normal stays pending.
TEST(NormalZiggurat, LeavesThePolarSpareAlone) {
  RandomStream with(3, "test/ziggurat/spare"), without(3, "test/ziggurat/spare");
  const double first = with.normal();
  EXPECT_EQ(first, without.normal());
  std::vector<double> noise(100);
  fill_normal_ziggurat(with, noise);
  EXPECT_EQ(with.normal(), without.normal());  // the spare of the first pair, in both
}
