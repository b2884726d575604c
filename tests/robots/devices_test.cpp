#include "robots/devices.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mite::robots {
namespace {

TEST(Devices, DefaultsAreValidPerKind) {
  for (RobotKind kind : {RobotKind::walker, RobotKind::quadrotor, RobotKind::rig}) {
    EXPECT_TRUE(default_devices(kind).validate().empty()) << kind_name(kind);
    EXPECT_EQ(kind_from_name(kind_name(kind)), kind);
  }
  EXPECT_FALSE(kind_from_name("hexapod").has_value());
  EXPECT_EQ(default_devices(RobotKind::quadrotor).battery_capacity_j, 3330.0);  // 250 mAh x 3.7 V
  EXPECT_EQ(default_devices(RobotKind::quadrotor).processor.macs_per_second, 1.68e8);
}

TEST(Devices, ValidationIsPrefixedByDevice) {
  DeviceParams d = default_devices(RobotKind::walker);
  d.battery_capacity_j = 0.0;
  d.processor.macs_per_second = -5.0;
  d.radio.bitrate_bps = 0.0;
  d.imu.rate_hz = -1.0;
  d.actuator_efficiency = 0.0;
  const sim::Problems p = d.validate();
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("actuator_efficiency: expected a number in (0, 1], got 0")));
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("battery/capacity_j: expected a number in (0, 9000), got 0")));
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("processor/macs_per_second:")));
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("radio/bitrate_bps:")));
  EXPECT_THAT(p, ::testing::Contains(::testing::HasSubstr("imu/rate_hz:")));
}

}  // namespace
}  // namespace mite::robots
