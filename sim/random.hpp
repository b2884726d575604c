#pragma once
// Named random streams. Every consumer owns a stream derived from (scenario seed, stable name),
// so adding a consumer never shifts another's draws. The generator is xoshiro256** seeded
// through SplitMix64; every distribution is our own code, because the standard library's
// distributions are allowed to differ between implementations.
#include <bit>
#include <cstdint>
#include <span>
#include <string_view>

namespace mite::sim {

// SplitMix64 step: advances `state` and returns the next output.
std::uint64_t splitmix64(std::uint64_t& state);

// 64-bit FNV-1a of the bytes of `text`; stable across platforms.
std::uint64_t fnv1a64(std::string_view text);

class RandomStream {
 public:
  // The stream for `name` under `seed`; the same pair always gives the same sequence.
  RandomStream(std::uint64_t seed, std::string_view name);

  // xoshiro256**. Defined here, inline, so that samplers in other files that call it once a
  // value (sim/normal_ziggurat.cpp: one per camera pixel) can keep the state in registers; out
  // of line, the call and the state's loads and stores cost as much as the generator itself.
  std::uint64_t next_u64() {
    const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = std::rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform01();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi);
  // Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
  std::uint64_t uniform_index(std::uint64_t n);
  // Uniform integer in [lo, hi] (inclusive), lo <= hi.
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi);
  // Standard normal by the Marsaglia polar method (uses only sqrt and log).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  // The next out.size() standard normals into `out`: the very values, in the same order, that
  // as many calls of normal() would return (a camera draws one per pixel; this is its fast path).
  void fill_normal(std::span<double> out);
  bool bernoulli(double p);
  // Index i drawn with probability weights[i] / sum(weights); weights >= 0, sum > 0.
  std::size_t discrete(std::span<const double> weights);

 private:
  void polar_pair(double& first, double& second);

  std::uint64_t s_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace mite::sim
