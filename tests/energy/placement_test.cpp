#include "energy/placement.hpp"

#include <gtest/gtest.h>

namespace mite::energy {
namespace {

BaseStation test_base_station() {
  BaseStation base;
  base.processor = {1e12, 1e12};  // 1 TMAC/s
  base.prices.mac_fp32_pj = 10.0;
  base.prices.networking_overhead = 1.0;
  return base;
}

const sim::ProcessorParams kRobotProcessor{1e6, 1e7};  // 1 MMAC/s, 10 Mop/s

TEST(PaperArithmetic, OffloadingOneFrameTakes1_31072SecondsAt1Mbps) {
  TaskWork work;
  work.input_bits = 128 * 128 * 8;
  const sim::LinkParams link;  // 1 Mbit/s, no header bits, no latency: the paper's case
  const PlacementEstimates e =
      estimate_placements("classifier", work, EnergyAccount(CostModel{}), kRobotProcessor, link, test_base_station());
  EXPECT_EQ(e.offload.uplink.count, 131'072);
  EXPECT_EQ(e.offload.uplink_bits_on_air, 1'310'720);
  EXPECT_EQ(e.offload.energy, 1'310'720'000'000);
  EXPECT_EQ(joules_from_femtojoules(e.offload.energy), 1.31072e-3);
  EXPECT_EQ(e.offload.uplink_time, 1'310'720'000);
  EXPECT_EQ(e.offload.latency, 1'310'720'000);
  EXPECT_DOUBLE_EQ(sim::to_seconds(e.offload.latency), 1.31072);
}

TEST(PaperArithmetic, OnboardInferenceCosts0_782368MicrojoulesAgainst1_31072Millijoules) {
  TaskWork work;
  work.compute.macs_fp32 = 782'368;
  work.input_bits = 128 * 128 * 8;
  const PlacementEstimates e =
      estimate_placements("classifier", work, EnergyAccount(CostModel{}), kRobotProcessor, sim::LinkParams{}, test_base_station());
  EXPECT_EQ(e.onboard.energy, 782'368'000);
  EXPECT_EQ(joules_from_femtojoules(e.onboard.energy), 0.782368e-6);
  ASSERT_EQ(e.onboard.usages.size(), 1u);
  EXPECT_EQ(e.onboard.usages[0].component, "classifier");
  EXPECT_EQ(e.onboard.latency, 782'368'000);  // 782'368 MACs at 1 MMAC/s
  EXPECT_EQ(e.offload.energy, 1'310'720'000'000);
  // Offloading is more than a thousand times dearer for the robot.
  EXPECT_GT(e.offload.energy, 1'000 * e.onboard.energy);
}

TEST(Placement, HeadersPacketsLatencyAndRemoteComputeAddUp) {
  TaskWork work;
  work.compute.macs_int8 = 2'000'000;
  work.compute.elementwise_ops = 600;
  work.compute.comparisons = 400;
  work.input_bits = 2'500;
  work.output_bits = 10;
  sim::LinkParams link;
  link.bitrate_bps = 250'000;
  link.header_bits_per_packet = 100;
  link.payload_bits_per_packet = 1'000;
  link.latency = 2 * sim::kMillisecond;
  CostModel robot;
  robot.networking_overhead = 2.0;
  robot.radio_rx_nj_per_bit = 0.5;
  BaseStation base = test_base_station();
  base.prices.networking_overhead = 3.0;
  base.prices.mac_int8_pj = 1.0;

  const PlacementEstimates e = estimate_placements("vo", work, EnergyAccount(robot), kRobotProcessor, link, base);
  const OffloadEstimate& o = e.offload;
  EXPECT_EQ(o.uplink_packets, 3);
  EXPECT_EQ(o.uplink.count, 2'500 + 3 * 100);
  EXPECT_EQ(o.uplink_bits_on_air, 5'600);
  EXPECT_EQ(o.uplink_energy, 5'600'000'000);        // 5600 bits x 1 nJ
  EXPECT_EQ(o.uplink_time, 22'400'000 + 2'000'000);  // 5600 bits at 250 kbit/s + latency
  EXPECT_EQ(o.downlink_packets, 1);
  EXPECT_EQ(o.downlink.count, 110);
  EXPECT_EQ(o.downlink_energy, 55'000'000);  // 110 bits x 0.5 nJ, no overhead on receiving
  EXPECT_EQ(o.downlink_bits_on_air, 330);    // the base station's overhead
  EXPECT_EQ(o.downlink_time, 1'320'000 + 2'000'000);
  EXPECT_EQ(o.remote_compute_time, 2'000 + 1);  // 2e6 MACs, then 600 element-wise ops + 400 comparisons at 1e12/s
  EXPECT_EQ(o.latency, o.uplink_time + o.remote_compute_time + o.downlink_time);
  EXPECT_EQ(o.energy, o.uplink_energy + o.downlink_energy);
  // Base station: 2e6 int8 MACs at 1 pJ + 1000 ops and comparisons at 1 pJ + receiving 2800 bits at 1 nJ
  // + sending 110 bits x3 at 1 nJ. Never part of the robot's energy.
  EXPECT_EQ(o.base_station_energy, 2'000'000'000 + 1'000'000 + 2'800'000'000 + 330'000'000);

  EXPECT_EQ(e.onboard.energy, 2'000'000 * 230 + 1'000'000);
  ASSERT_EQ(e.onboard.usages.size(), 3u);  // int8 MACs, element-wise ops, comparisons
  EXPECT_EQ(e.onboard.latency, 2 * sim::kSecond + 100'000);
}

TEST(Placement, ADirectionWithoutBitsTakesNoTime) {
  TaskWork work;
  work.input_bits = 0;
  work.output_bits = 0;
  sim::LinkParams link;
  link.latency = sim::kMillisecond;
  const PlacementEstimates e =
      estimate_placements("t", work, EnergyAccount(CostModel{}), kRobotProcessor, link, test_base_station());
  EXPECT_EQ(e.offload.latency, 0);
  EXPECT_EQ(e.offload.energy, 0);
  EXPECT_EQ(e.offload.uplink_packets, 0);
}

TEST(Placement, PacketsAndFrameBits) {
  sim::LinkParams link;
  link.payload_bits_per_packet = 8;
  link.header_bits_per_packet = 2;
  EXPECT_EQ(packets_for(0, link), 0);
  EXPECT_EQ(packets_for(8, link), 1);
  EXPECT_EQ(packets_for(9, link), 2);
  EXPECT_EQ(frame_bits(9, link), 13);
}

TEST(Placement, InvalidParametersAreNamed) {
  sim::LinkParams link;
  link.bitrate_bps = 0.0;
  link.header_bits_per_packet = -1;
  link.payload_bits_per_packet = 0;
  link.latency = -5;
  const auto link_problems = link.validate();
  ASSERT_EQ(link_problems.size(), 4u);
  EXPECT_EQ(link_problems[0].rfind("bitrate_bps:", 0), 0u);
  EXPECT_EQ(link_problems[1].rfind("header_bits_per_packet:", 0), 0u);
  EXPECT_EQ(link_problems[2].rfind("payload_bits_per_packet:", 0), 0u);
  EXPECT_EQ(link_problems[3].rfind("latency:", 0), 0u);

  const auto processor_problems = sim::ProcessorParams{}.validate();
  ASSERT_EQ(processor_problems.size(), 2u);
  EXPECT_EQ(processor_problems[0].rfind("macs_per_second:", 0), 0u);

  BaseStation base = test_base_station();
  base.prices.radio_rx_nj_per_bit = -1.0;
  const auto base_problems = validate(base);
  ASSERT_EQ(base_problems.size(), 1u);
  EXPECT_EQ(base_problems[0].rfind("prices/radio_rx_nj_per_bit:", 0), 0u);
  EXPECT_TRUE(validate(test_base_station()).empty());
  EXPECT_TRUE(sim::LinkParams{}.validate().empty());

  AdaptiveRule rule;
  rule.min_battery_fraction = 1.5;
  rule.deadline = 0;
  EXPECT_EQ(validate(rule).size(), 2u);
  EXPECT_TRUE(validate(AdaptiveRule{}).empty());
}

PlacementEstimates estimates_with(Femtojoules onboard_energy, Femtojoules offload_energy,
                                  sim::Time offload_latency) {
  PlacementEstimates e;
  e.onboard.energy = onboard_energy;
  e.offload.energy = offload_energy;
  e.offload.latency = offload_latency;
  return e;
}

TEST(AdaptiveRule, OffloadsWhileBatteryIsAboveThresholdAndLinkIsUp) {
  const AdaptiveRule rule;  // threshold 0.2, no deadline
  const auto e = estimates_with(1, 1'000, sim::kSecond);
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {0.9, true}, e), Placement::offload);
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {0.2, true}, e), Placement::onboard);
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {0.21, true}, e), Placement::offload);
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {0.9, false}, e), Placement::onboard);
}

TEST(AdaptiveRule, RespectsDeadlineAndOptionalEnergyTest) {
  AdaptiveRule rule;
  rule.deadline = sim::kSecond;
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {1.0, true}, estimates_with(1, 2, sim::kSecond)),
            Placement::offload);
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {1.0, true},
                             estimates_with(1, 2, sim::kSecond + 1)),
            Placement::onboard);
  rule.offload_only_if_cheaper = true;
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {1.0, true}, estimates_with(1, 2, 10)),
            Placement::onboard);
  EXPECT_EQ(choose_placement(PlacementPolicy::adaptive, rule, {1.0, true}, estimates_with(3, 2, 10)),
            Placement::offload);
}

TEST(AdaptiveRule, FixedPoliciesIgnoreConditions) {
  const auto e = estimates_with(1, 2, 3);
  EXPECT_EQ(choose_placement(PlacementPolicy::offload, AdaptiveRule{}, {0.0, false}, e), Placement::offload);
  EXPECT_EQ(choose_placement(PlacementPolicy::onboard, AdaptiveRule{}, {1.0, true}, e), Placement::onboard);
  EXPECT_EQ(policy_from_name("adaptive"), PlacementPolicy::adaptive);
  EXPECT_EQ(policy_from_name("cloud"), std::nullopt);
  EXPECT_EQ(placement_name(Placement::offload), "offload");
}

}  // namespace
}  // namespace mite::energy
