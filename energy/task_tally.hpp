#pragma once
// Per-task totals over a run, for the report's tasks[] rows: what the robot really paid for the
// task (every charge the account booked for it, retransmissions included), what became of its
// results (delivered, lost on the radio), and what each placement would have cost had every
// invocation used it.
#include <cstdint>

#include "energy/placement.hpp"
#include "energy/units.hpp"
#include "sim/time.hpp"

namespace mite::energy {

struct TaskTally {
  std::int64_t invocations = 0;
  std::int64_t offloaded = 0;  // invocations that ran on the base station
  // Results: delivered to the robot, or lost (a transfer ran out of retries). The rest of the
  // invocations produced none: cut off by the battery emptying, or still in flight at the end.
  std::int64_t delivered = 0;
  std::int64_t lost = 0;
  Femtojoules paid = 0;          // what the account booked for the task: the robot's ledger share
  Femtojoules onboard = 0;       // estimate: robot energy had every invocation run on board
  Femtojoules offload = 0;       // estimate: had every invocation been offloaded, first tries only
  Femtojoules base_station = 0;  // estimate: base station energy of the invocations offloaded
  // Delivered results only: from the invocation to the result in the robot's hands, with
  // retransmissions and queue waits.
  sim::Time latency_total = 0;
  sim::Time latency_max = 0;
  // Offloaded invocations whose transfers queued on a shared channel (robots/shared_channel.hpp):
  // how many got their uplink slot, and the waits granted so far (uplink, and downlink once the
  // reply got its slot). All 0 on a private link.
  std::int64_t queued = 0;
  sim::Time queue_wait_total = 0;
  sim::Time queue_wait_max = 0;  // of one invocation, uplink + downlink
};

// Adds one invocation that ran at `chosen` to `tally`: the counts and the estimates.
// Throws std::overflow_error on overflow, leaving `tally` unchanged (as do all below).
void record_invocation(TaskTally& tally, Placement chosen, const PlacementEstimates& estimates);

// Adds energy the account booked for the task (the femtojoules EnergyAccount::charge returned).
void record_paid(TaskTally& tally, Femtojoules booked);

// Counts one result: delivered `latency` ns after its invocation, or lost.
void record_result(TaskTally& tally, bool delivered, sim::Time latency);

// The queue waits of one offloaded invocation on the shared channel, recorded as they are
// granted: its uplink's (when it starts) and then its reply's (when the base station has it),
// `uplink_wait` being the first of the two.
void record_uplink_wait(TaskTally& tally, sim::Time wait);
void record_downlink_wait(TaskTally& tally, sim::Time uplink_wait, sim::Time wait);

// Mean queue wait in seconds per invocation that got its uplink slot; 0 before any.
double mean_queue_wait_s(const TaskTally& tally);

// Mean latency in seconds of the delivered results; 0 before any.
double mean_latency_s(const TaskTally& tally);

}  // namespace mite::energy
