// The kernel's validation vocabulary (sim/problems.hpp): one number formatter, one did-you-mean,
// one wording per rule, and problems collected, not thrown one at a time.
#include "sim/problems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mite::sim {
namespace {

TEST(Problems, NumbersAreTheShortestTextThatReadsBack) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_number(1.31072e-3), "0.00131072");
  EXPECT_EQ(format_number(1e-15), "1e-15");
  EXPECT_EQ(format_number(-1.0), "-1");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
}

TEST(Problems, DidYouMeanSuggestsOnlyLikelyTypos) {
  EXPECT_EQ(did_you_mean("duraton_s", {"name", "duration_s", "seed"}).value_or(""), "duration_s");
  EXPECT_EQ(did_you_mean("batch_sise", {"epochs", "batch_size"}).value_or(""), "batch_size");
  EXPECT_FALSE(did_you_mean("gravity", {"gravity_m_s2", "dt_s"}).has_value());  // 5 edits for 7 letters
  EXPECT_FALSE(did_you_mean("zzzzzz", {"name", "seed"}).has_value());
  // Ties go to the earlier candidate.
  EXPECT_EQ(did_you_mean("ab", {"ax", "ay"}).value_or(""), "ax");
}

TEST(Problems, EachRuleNamesItsFieldAndTheValue) {
  Problems p;
  require_int_in(p, "legs", 3, 4, 8);
  require_at_least(p, "epochs", -1, 0);
  require_at_most_available(p, "clusters", 20, 10, "points");
  require_in(p, "sigma", 300.0, 0.0, 255.0);
  require_above(p, "far_m", 0.005, 0.005);
  require_finite(p, "cx", std::numeric_limits<double>::quiet_NaN());
  require_positive(p, "rate", 0.0);
  require_non_negative(p, "price", -1.0);
  require_ordered(p, "lo", 2.0, "hi", 1.0);
  const Problems expected{
      "legs: expected an integer in [4, 8], got 3",
      "epochs: expected an integer >= 0, got -1",
      "clusters: expected at most the 10 points available, got 20",
      "sigma: expected a number in [0, 255], got 300",
      "far_m: expected a number > 0.005, got 0.005",
      "cx: expected a finite number, got nan",
      "rate: expected a finite number > 0, got 0",
      "price: expected a finite number >= 0, got -1",
      "hi: expected a number > lo (2), got 1",
  };
  EXPECT_EQ(p, expected);
}

TEST(Problems, ValuesWithinTheRulesAddNothing) {
  Problems p;
  require_int_in(p, "legs", 4, 4, 8);
  require_in(p, "sigma", 255.0, 0.0, 255.0);
  require_positive(p, "rate", 1e-300);
  require_non_negative(p, "price", 0.0);
  require_ordered(p, "lo", 1.0, "hi", 2.0);
  EXPECT_TRUE(p.empty());
}

TEST(Problems, NestedProblemsKeepTheirPathAndAllAreThrownTogether) {
  Problems inner;
  require_positive(inner, "macs_per_second", 0.0);
  require_positive(inner, "elementwise_ops_per_second", -1.0);
  Problems outer;
  append_nested(outer, "processor", inner);
  ASSERT_EQ(outer.size(), 2u);
  EXPECT_EQ(outer[0], "processor/macs_per_second: expected a finite number > 0, got 0");
  try {
    throw_if_any(outer, "base station");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "base station: processor/macs_per_second: expected a finite number > 0, got 0; "
              "processor/elementwise_ops_per_second: expected a finite number > 0, got -1");
  }
  EXPECT_NO_THROW(throw_if_any({}, "nothing"));
}

}  // namespace
}  // namespace mite::sim
