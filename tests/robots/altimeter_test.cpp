#include "robots/altimeter.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace mite::robots {
namespace {

TEST(Altimeter, ReadsOnItsRateWithItsNoiseFromItsOwnStream) {
  AltimeterParams p;
  p.rate_hz = 50.0;
  p.noise_sigma_m = 0.01;
  Altimeter a(p, sim::RandomStream(7, "robot/scout/altimeter"));
  EXPECT_TRUE(a.due(0));
  double sum = 0, sum2 = 0;
  int n = 0;
  for (sim::Time t = 0; t < 200 * sim::kSecond; t += sim::kMillisecond) {
    if (!a.due(t)) continue;
    const AltimeterReading r = a.read(t, 0.4);
    ASSERT_TRUE(r.range_m.has_value());
    EXPECT_EQ(r.time, t);
    sum += *r.range_m - 0.4;
    sum2 += (*r.range_m - 0.4) * (*r.range_m - 0.4);
    ++n;
  }
  EXPECT_EQ(n, 10000);  // 50 Hz over 200 s
  EXPECT_EQ(a.readings(), 10000);
  EXPECT_NEAR(sum / n, 0.0, 4 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.01 * 0.03);
  // Another seed or name gives other draws; the same gives the same.
  Altimeter same(p, sim::RandomStream(7, "robot/scout/altimeter")), other(p, sim::RandomStream(7, "robot/other/altimeter"));
  Altimeter first(p, sim::RandomStream(7, "robot/scout/altimeter"));
  const double r0 = *first.read(0, 0.4).range_m;
  EXPECT_EQ(*same.read(0, 0.4).range_m, r0);
  EXPECT_NE(*other.read(0, 0.4).range_m, r0);
}

TEST(Altimeter, OutOfRangeIsNoReadingButStillAReading) {
  AltimeterParams p;  // 0.04 .. 1.3 m
  Altimeter a(p, sim::RandomStream(1, "alt"));
  EXPECT_FALSE(a.read(0, 0.02).range_m.has_value());
  EXPECT_FALSE(a.read(20 * sim::kMillisecond, 1.5).range_m.has_value());
  EXPECT_FALSE(a.read(40 * sim::kMillisecond, std::nullopt).range_m.has_value());
  EXPECT_TRUE(a.read(60 * sim::kMillisecond, 1.0).range_m.has_value());
  EXPECT_EQ(a.readings(), 4);  // each fired, each is paid for
  EXPECT_FALSE(a.due(61 * sim::kMillisecond));
  EXPECT_TRUE(a.due(80 * sim::kMillisecond));
}

TEST(Altimeter, ParamsAreValidated) {
  AltimeterParams bad;
  bad.rate_hz = 0;
  bad.noise_sigma_m = -1;
  bad.max_range_m = 0.01;  // below min_range_m
  const sim::Problems problems = bad.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("rate_hz"), std::string::npos);
  EXPECT_NE(problems[1].find("noise_sigma_m"), std::string::npos);
  EXPECT_NE(problems[2].find("max_range_m"), std::string::npos);
  EXPECT_THROW(Altimeter(bad, sim::RandomStream(1, "alt")), std::invalid_argument);
}

}  // namespace
}  // namespace mite::robots
