#include "autonomy/navigate/dynamic_threshold.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mite::navigate {

sim::Problems DynamicThresholdParams::validate() const {
  sim::Problems problems;
  const bool explicit_range = count_lo != 0 || count_hi != 0;
  if (explicit_range && (count_lo == 0 || count_hi < count_lo)) {
    problems.push_back("count_lo, count_hi: expected 0 < count_lo <= count_hi (or both 0 to scale the reference range), got " +
                       std::to_string(count_lo) + ", " + std::to_string(count_hi));
  }
  if (reference_lo == 0 || reference_hi < reference_lo) {
    problems.push_back("reference_lo, reference_hi: expected 0 < reference_lo <= reference_hi, got " +
                       std::to_string(reference_lo) + ", " + std::to_string(reference_hi));
  }
  if (reference_width <= 0) problems.push_back("reference_width: expected a positive integer, got " + std::to_string(reference_width));
  if (reference_height <= 0) problems.push_back("reference_height: expected a positive integer, got " + std::to_string(reference_height));
  if (!(up_rate > 1.0) || !std::isfinite(up_rate)) problems.push_back("up_rate: expected a finite number > 1, got " + sim::format_number(up_rate));
  if (!(down_rate > 0.0 && down_rate < 1.0)) problems.push_back("down_rate: expected a number in (0, 1), got " + sim::format_number(down_rate));
  sim::require_positive(problems, "min_threshold", min_threshold);
  if (!(max_threshold >= min_threshold) || !std::isfinite(max_threshold)) problems.push_back("max_threshold: expected a finite number >= min_threshold, got " + sim::format_number(max_threshold));
  if (!(initial_threshold >= min_threshold && initial_threshold <= max_threshold)) {
    problems.push_back("initial_threshold: expected a number in [min_threshold, max_threshold], got " + sim::format_number(initial_threshold));
  }
  return problems;
}

DynamicThresholdParams slipd_dynamic_threshold_defaults() {
  DynamicThresholdParams params;
  params.initial_threshold = 1.0;
  params.min_threshold = 1e-3;
  params.max_threshold = 1e3;
  return params;
}

CountRange count_range_for(const DynamicThresholdParams& params, int width, int height) {
  if (params.count_lo != 0 || params.count_hi != 0) return {params.count_lo, params.count_hi};
  if (width <= 0 || height <= 0) throw std::invalid_argument("count_range_for: image size must be positive");
  const double ratio = (static_cast<double>(width) * height) /
                       (static_cast<double>(params.reference_width) * params.reference_height);
  CountRange range;
  range.lo = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(static_cast<double>(params.reference_lo) * ratio)));
  range.hi = std::max(range.lo, static_cast<std::size_t>(std::llround(static_cast<double>(params.reference_hi) * ratio)));
  return range;
}

double next_threshold(double threshold, std::size_t count, CountRange range,
                      const DynamicThresholdParams& params) {
  if (count > range.hi) {
    threshold *= params.up_rate;
  } else if (count < range.lo) {
    threshold *= params.down_rate;
  }
  return std::clamp(threshold, params.min_threshold, params.max_threshold);
}

}  // namespace mite::navigate
