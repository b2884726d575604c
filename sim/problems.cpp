#include "sim/problems.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace mite::sim {
namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

void add(Problems& problems, std::string_view field, const std::string& message) {
  problems.push_back(std::string(field) + ": " + message);
}

}  // namespace

std::string format_number(double value) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

std::optional<std::string> did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = edit_distance(word, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

void require_int_in(Problems& problems, std::string_view field, long long value, long long lo, long long hi) {
  if (lo <= value && value <= hi) return;
  add(problems, field,
      "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(value));
}

void require_at_least(Problems& problems, std::string_view field, long long value, long long minimum) {
  if (value >= minimum) return;
  add(problems, field, "expected an integer >= " + std::to_string(minimum) + ", got " + std::to_string(value));
}

void require_at_most_available(Problems& problems, std::string_view field, long long value, long long available,
                               std::string_view things) {
  if (value <= available) return;
  add(problems, field,
      "expected at most the " + std::to_string(available) + " " + std::string(things) + " available, got " +
          std::to_string(value));
}

void require_in(Problems& problems, std::string_view field, double value, double lo, double hi) {
  if (lo <= value && value <= hi) return;  // NaN fails both comparisons
  add(problems, field,
      "expected a number in [" + format_number(lo) + ", " + format_number(hi) + "], got " + format_number(value));
}

void require_above(Problems& problems, std::string_view field, double value, double lo) {
  if (std::isfinite(value) && value > lo) return;
  add(problems, field, "expected a number > " + format_number(lo) + ", got " + format_number(value));
}

void require_finite(Problems& problems, std::string_view field, double value) {
  if (std::isfinite(value)) return;
  add(problems, field, "expected a finite number, got " + format_number(value));
}

void require_positive(Problems& problems, std::string_view field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  add(problems, field, "expected a finite number > 0, got " + format_number(value));
}

void require_non_negative(Problems& problems, std::string_view field, double value) {
  if (std::isfinite(value) && value >= 0.0) return;
  add(problems, field, "expected a finite number >= 0, got " + format_number(value));
}

void require_ordered(Problems& problems, std::string_view min_field, double minimum, std::string_view max_field,
                     double maximum) {
  require_finite(problems, min_field, minimum);
  require_finite(problems, max_field, maximum);
  if (std::isfinite(minimum) && std::isfinite(maximum) && !(maximum > minimum)) {
    add(problems, max_field,
        "expected a number > " + std::string(min_field) + " (" + format_number(minimum) + "), got " +
            format_number(maximum));
  }
}

void append_nested(Problems& problems, std::string_view prefix, const Problems& inner) {
  for (const std::string& problem : inner) problems.push_back(std::string(prefix) + "/" + problem);
}

void throw_if_any(const Problems& problems, std::string_view what) {
  if (problems.empty()) return;
  std::string text = std::string(what) + ": ";
  for (std::size_t i = 0; i < problems.size(); ++i) text += (i ? "; " : "") + problems[i];
  throw std::invalid_argument(text);
}

}  // namespace mite::sim
