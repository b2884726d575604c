#pragma once
// The one vocabulary of work ("count, don't charge"): what every algorithm says it did, and the
// only thing energy/ prices. An algorithm may keep its own detail beside it (the detector's
// candidates, a model's per-layer table, the dynamics model's calls) for its reports; its
// ops() turns that detail into these counts by the algorithm's own counting rule.
#include <cstdint>

namespace mite::sim {

// The precision of a multiply-accumulate: its price differs by a factor of about 20.
enum class Precision { fp32, int8, ternary };

struct OpCounts {
  std::int64_t macs_fp32 = 0;
  std::int64_t macs_int8 = 0;
  std::int64_t macs_ternary = 0;
  std::int64_t elementwise_ops = 0;  // activations, scalings, adds that are not MACs
  std::int64_t comparisons = 0;      // threshold tests, argmin steps, max-pool compares

  // All MACs, whatever their precision; std::overflow_error past int64.
  std::int64_t total_macs() const;
  std::int64_t& macs(Precision precision);
  // Adds `other` count by count; std::overflow_error (and no change) on overflow.
  OpCounts& operator+=(const OpCounts& other);
  friend bool operator==(const OpCounts&, const OpCounts&) = default;
};

}  // namespace mite::sim
