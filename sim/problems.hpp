#pragma once
// Validation problems: the one vocabulary every validator of mite writes in, from a robot's
// parameter struct to a scenario file. A problem is one line "<path>: <message>", the path being
// a JSON pointer ("/robots/0/mass_kg") or, inside a module's validate(), the field path relative
// to the struct ("legs", "processor/macs_per_second") that the reader of the file prefixes with
// the struct's own pointer. Problems are collected, never thrown one at a time, so a user sees
// all of them at once; throw_if_any turns them into one exception where a caller cannot go on.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mite::sim {

using Problems = std::vector<std::string>;

// The shortest decimal that reads back to the same double (std::to_chars): "0.1", not
// "0.10000000000000001"; "1e-15", "nan", "inf". Messages and CSV files alike, so output is
// byte-identical across runs and platforms.
std::string format_number(double value);

// The candidate nearest to `word` by edit distance, if near enough to be a likely typo: at most
// max(2, |word| / 3) edits. Ties go to the earlier candidate.
std::optional<std::string> did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

// Each adds "<field>: expected ..., got <value>" when the value breaks the rule (NaN breaks all).
void require_int_in(Problems& problems, std::string_view field, long long value, long long lo, long long hi);
void require_at_least(Problems& problems, std::string_view field, long long value, long long minimum);
// "expected at most the N <things> available, got V" when value > available.
void require_at_most_available(Problems& problems, std::string_view field, long long value, long long available,
                               std::string_view things);
void require_in(Problems& problems, std::string_view field, double value, double lo, double hi);
// value finite and > lo: "expected a number > lo".
void require_above(Problems& problems, std::string_view field, double value, double lo);
void require_finite(Problems& problems, std::string_view field, double value);
// value finite and > 0: "expected a finite number > 0".
void require_positive(Problems& problems, std::string_view field, double value);
// value finite and >= 0: "expected a finite number >= 0".
void require_non_negative(Problems& problems, std::string_view field, double value);
// Both bounds finite and maximum > minimum; the problem names the offending field.
void require_ordered(Problems& problems, std::string_view min_field, double minimum, std::string_view max_field,
                     double maximum);

// Appends `inner`, each problem prefixed "<prefix>/".
void append_nested(Problems& problems, std::string_view prefix, const Problems& inner);

// std::invalid_argument("<what>: p1; p2") when `problems` is not empty.
void throw_if_any(const Problems& problems, std::string_view what);

}  // namespace mite::sim
