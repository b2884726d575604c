#include "energy/task_tally.hpp"

#include <gtest/gtest.h>

namespace mite::energy {
namespace {

PlacementEstimates estimates(Femtojoules onboard, sim::Time onboard_latency, Femtojoules offload,
                             sim::Time offload_latency, Femtojoules base) {
  PlacementEstimates e;
  e.onboard.energy = onboard;
  e.onboard.latency = onboard_latency;
  e.offload.energy = offload;
  e.offload.latency = offload_latency;
  e.offload.base_station_energy = base;
  return e;
}

TEST(TaskTally, KeepsWhatWasPaidAndBothEstimates) {
  TaskTally tally;
  EXPECT_EQ(mean_latency_s(tally), 0.0);
  record_invocation(tally, Placement::onboard, estimates(10, 100, 1'000, 5'000, 7));
  record_invocation(tally, Placement::offload, estimates(20, 300, 2'000, 9'000, 9));
  record_invocation(tally, Placement::onboard, estimates(30, 200, 3'000, 1'000, 11));
  EXPECT_EQ(tally.invocations, 3);
  EXPECT_EQ(tally.offloaded, 1);
  EXPECT_EQ(tally.paid, 0);  // only what the account booked counts, not the estimates
  EXPECT_EQ(tally.onboard, 60);
  EXPECT_EQ(tally.offload, 6'000);
  EXPECT_EQ(tally.base_station, 9);  // only the offloaded invocation
  // The offload's uplink needed retransmissions: 2,600 fJ booked, not the 2,000 estimated.
  record_paid(tally, 10);
  record_paid(tally, 2'600);
  record_paid(tally, 30);
  EXPECT_EQ(tally.paid, 2'640);
}

TEST(TaskTally, LatencyIsOverDeliveredResultsAndLostOnesAreCounted) {
  TaskTally tally;
  for (int i = 0; i < 4; ++i) record_invocation(tally, Placement::offload, estimates(0, 0, 1, 5'000, 0));
  record_result(tally, true, 5'000);
  record_result(tally, false, 7'000);  // lost: its latency is no result's
  record_result(tally, true, 9'000);   // retransmissions made it late
  EXPECT_EQ(tally.delivered, 2);
  EXPECT_EQ(tally.lost, 1);           // the fourth is still in flight
  EXPECT_EQ(tally.latency_total, 14'000);
  EXPECT_EQ(tally.latency_max, 9'000);
  EXPECT_DOUBLE_EQ(mean_latency_s(tally), 7'000e-9);
}

TEST(TaskTally, QueueWaitsAreKeptPerInvocation) {
  TaskTally tally;
  EXPECT_EQ(mean_queue_wait_s(tally), 0.0);
  record_invocation(tally, Placement::offload, estimates(0, 0, 1, 5'000, 0));
  record_invocation(tally, Placement::offload, estimates(0, 0, 1, 5'000, 0));
  record_uplink_wait(tally, 0);
  record_uplink_wait(tally, 2'000);  // the second one queued behind someone
  EXPECT_EQ(tally.queued, 2);
  EXPECT_EQ(tally.queue_wait_max, 2'000);
  record_downlink_wait(tally, 0, 500);
  record_downlink_wait(tally, 2'000, 1'000);  // its reply waited too: 3,000 in all
  EXPECT_EQ(tally.queued, 2);
  EXPECT_EQ(tally.queue_wait_total, 3'500);
  EXPECT_EQ(tally.queue_wait_max, 3'000);
  EXPECT_DOUBLE_EQ(mean_queue_wait_s(tally), 1'750e-9);
  tally.queue_wait_total = std::numeric_limits<sim::Time>::max();
  const TaskTally before = tally;
  EXPECT_THROW(record_downlink_wait(tally, 0, 1), std::overflow_error);
  EXPECT_EQ(tally.queued, before.queued);
  EXPECT_EQ(tally.queue_wait_max, before.queue_wait_max);
}

TEST(TaskTally, OverflowLeavesTheTallyUnchanged) {
  TaskTally tally;
  tally.onboard = std::numeric_limits<Femtojoules>::max();
  EXPECT_THROW(record_invocation(tally, Placement::onboard, estimates(1, 1, 1, 1, 1)), std::overflow_error);
  EXPECT_EQ(tally.invocations, 0);
  EXPECT_EQ(tally.offload, 0);
}

}  // namespace
}  // namespace mite::energy
