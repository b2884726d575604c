#include "sim/op_counts.hpp"

#include <stdexcept>

namespace mite::sim {

std::int64_t OpCounts::total_macs() const {
  std::int64_t total = 0;
  if (__builtin_add_overflow(macs_fp32, macs_int8, &total) || __builtin_add_overflow(total, macs_ternary, &total))
    throw std::overflow_error("MAC count overflows int64");
  return total;
}

std::int64_t& OpCounts::macs(Precision precision) {
  switch (precision) {
    case Precision::fp32: return macs_fp32;
    case Precision::int8: return macs_int8;
    case Precision::ternary: return macs_ternary;
  }
  throw std::invalid_argument("unknown precision");
}

OpCounts& OpCounts::operator+=(const OpCounts& other) {
  OpCounts sum;
  if (__builtin_add_overflow(macs_fp32, other.macs_fp32, &sum.macs_fp32) ||
      __builtin_add_overflow(macs_int8, other.macs_int8, &sum.macs_int8) ||
      __builtin_add_overflow(macs_ternary, other.macs_ternary, &sum.macs_ternary) ||
      __builtin_add_overflow(elementwise_ops, other.elementwise_ops, &sum.elementwise_ops) ||
      __builtin_add_overflow(comparisons, other.comparisons, &sum.comparisons))
    throw std::overflow_error("compute work overflows int64");
  return *this = sum;
}

}  // namespace mite::sim
