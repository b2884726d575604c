#include "autonomy/explore/energy_return.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mite::explore {
namespace {

TEST(EnergyReturn, EnergyPerMetre) {
  EXPECT_EQ((EnergyPerMetre{3.0, 2.0}.value_j_per_m()), 1.5);
  EXPECT_EQ((EnergyPerMetre{3.0, 0.0}.value_j_per_m()), 0.0);  // before moving
}

TEST(EnergyReturn, FiresExactlyAtTheMarginBoundary) {
  ReturnParams params;
  params.margin = 0.25;
  const EnergyPerMetre measured{1.0, 2.0};  // 0.5 J/m
  // Needed: 1.25 * 2 m * 0.5 J/m = 1.25 J, exact in binary.
  EXPECT_TRUE(should_return(2.0, measured, 1.25, params));
  EXPECT_TRUE(should_return(2.0, measured, std::nextafter(1.25, 0.0), params));
  EXPECT_FALSE(should_return(2.0, measured, std::nextafter(1.25, 2.0), params));
  EXPECT_FALSE(should_return(2.0, measured, 3.0, params));
  params.margin = 0.0;  // without the margin 1 J is enough
  EXPECT_FALSE(should_return(2.0, measured, 1.125, params));
  EXPECT_TRUE(should_return(2.0, measured, 1.0, params));
}

TEST(EnergyReturn, FloorAppliesBeforeTheRobotHasMoved) {
  ReturnParams params;
  params.margin = 0.0;
  params.min_energy_per_m_j = 0.5;
  EXPECT_TRUE(should_return(4.0, EnergyPerMetre{}, 2.0, params));
  EXPECT_FALSE(should_return(4.0, EnergyPerMetre{}, 2.5, params));
  EXPECT_TRUE(should_return(4.0, EnergyPerMetre{8.0, 4.0}, 8.0, params));  // measured 2 J/m > floor
  EXPECT_FALSE(should_return(0.0, EnergyPerMetre{8.0, 4.0}, 0.001, params));  // at home
}

}  // namespace
}  // namespace mite::explore
