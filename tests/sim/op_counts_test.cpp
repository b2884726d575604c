// The one op-count vocabulary (sim/op_counts.hpp) and the device rates that time it
// (sim/device_params.hpp, sim/time.hpp).
#include "sim/op_counts.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "sim/device_params.hpp"
#include "sim/time.hpp"

namespace mite::sim {
namespace {

TEST(OpCounts, MacsAreCountedByPrecisionAndSummedWithoutWrapping) {
  OpCounts a;
  a.macs(Precision::fp32) += 10;
  a.macs(Precision::int8) += 5;
  a.macs(Precision::ternary) += 1;
  a.elementwise_ops = 7;
  EXPECT_EQ(a.macs_fp32, 10);
  EXPECT_EQ(a.macs_int8, 5);
  EXPECT_EQ(a.total_macs(), 16);
  OpCounts b = a;
  b += a;
  EXPECT_EQ(b.total_macs(), 32);
  EXPECT_EQ(b.elementwise_ops, 14);
  OpCounts huge;
  huge.elementwise_ops = std::numeric_limits<std::int64_t>::max();
  OpCounts c = b;
  EXPECT_THROW(c += huge, std::overflow_error);
  EXPECT_EQ(c, b);  // unchanged
}

TEST(DeviceRates, ProcessorHasNoDefaultAndTheLinkThePapers) {
  EXPECT_EQ(ProcessorParams{}.validate().size(), 2u);
  EXPECT_TRUE((ProcessorParams{1.68e8, 1.68e8}.validate().empty()));
  EXPECT_TRUE(LinkParams{}.validate().empty());
  LinkParams link;
  link.payload_bits_per_packet = 0;
  link.latency = -1;
  const Problems p = link.validate();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "payload_bits_per_packet: expected an integer in [1, 1000000000], got 0");
  EXPECT_EQ(p[1], "latency: expected a time >= 0, got -1 ns");
}

TEST(DeviceRates, DurationsRoundUpToAWholeNanosecond) {
  EXPECT_EQ(duration_for(1, 3.0), 333'333'334);
  EXPECT_EQ(duration_for(3, 3.0), kSecond);
  EXPECT_EQ(duration_for(0, 3.0), 0);
  EXPECT_EQ(duration_for(1, 1.5e9), 1);  // 0.67 ns
  EXPECT_EQ(duration_for(1'000, 2.5), 400 * kSecond);  // non-integral rate
  EXPECT_THROW(duration_for(1, 0.0), std::invalid_argument);
  EXPECT_THROW(duration_for(-1, 1.0), std::invalid_argument);
  EXPECT_THROW(duration_for(std::numeric_limits<std::int64_t>::max(), 1.0), std::overflow_error);
}

}  // namespace
}  // namespace mite::sim
