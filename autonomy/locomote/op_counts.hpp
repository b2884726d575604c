#pragma once
// What a locomotion algorithm did, in operations, with its own detail (the model calls);
// ops() gives the kernel's vocabulary (sim/op_counts.hpp) that energy/ turns into joules.
#include <cstdint>

#include "sim/op_counts.hpp"

namespace mite::locomote {

struct OpCounts {
  // Floating-point multiply-accumulates (a subtraction feeding a square-and-add counts as one).
  std::uint64_t multiply_accumulates = 0;
  // Element-wise operations that are not MACs: exp, sqrt, divisions, activations.
  std::uint64_t elementwise = 0;
  // Comparisons (argmin/argmax steps, sorting).
  std::uint64_t comparisons = 0;
  // Calls of a learned dynamics model (their MACs are added to multiply_accumulates when the
  // model states its cost per call).
  std::uint64_t model_predictions = 0;

  OpCounts& operator+=(const OpCounts& other) {
    multiply_accumulates += other.multiply_accumulates;
    elementwise += other.elementwise;
    comparisons += other.comparisons;
    model_predictions += other.model_predictions;
    return *this;
  }
  friend OpCounts operator+(OpCounts a, const OpCounts& b) { return a += b; }
  friend bool operator==(const OpCounts&, const OpCounts&) = default;

  // What energy/ prices: MACs at fp32, element-wise ops and comparisons as counted; the model
  // calls are detail for reports (their MACs are already in multiply_accumulates).
  sim::OpCounts ops() const {
    sim::OpCounts counts;
    counts.macs_fp32 = static_cast<std::int64_t>(multiply_accumulates);
    counts.elementwise_ops = static_cast<std::int64_t>(elementwise);
    counts.comparisons = static_cast<std::int64_t>(comparisons);
    return counts;
  }
};

}  // namespace mite::locomote
