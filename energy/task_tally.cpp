#include "energy/task_tally.hpp"

#include <algorithm>
#include <stdexcept>

namespace mite::energy {

namespace {
sim::Time checked_time_add(sim::Time a, sim::Time b) {
  sim::Time sum = 0;
  if (__builtin_add_overflow(a, b, &sum)) throw std::overflow_error("task latency total overflows int64 ns");
  return sum;
}

void add_queue_wait(TaskTally& tally, sim::Time earlier_wait, sim::Time wait, bool uplink) {
  TaskTally next = tally;  // updated as a whole, so an overflow leaves `tally` unchanged
  next.queue_wait_total = checked_time_add(next.queue_wait_total, wait);
  next.queued += uplink ? 1 : 0;
  next.queue_wait_max = std::max(next.queue_wait_max, checked_time_add(earlier_wait, wait));
  tally = next;
}
}  // namespace

void record_invocation(TaskTally& tally, Placement chosen, const PlacementEstimates& estimates) {
  const bool offloaded = chosen == Placement::offload;
  TaskTally next = tally;
  next.invocations += 1;
  next.offloaded += offloaded ? 1 : 0;
  next.onboard = checked_add(next.onboard, estimates.onboard.energy);
  next.offload = checked_add(next.offload, estimates.offload.energy);
  if (offloaded) next.base_station = checked_add(next.base_station, estimates.offload.base_station_energy);
  tally = next;
}

void record_paid(TaskTally& tally, Femtojoules booked) { tally.paid = checked_add(tally.paid, booked); }

void record_result(TaskTally& tally, bool delivered, sim::Time latency) {
  if (!delivered) {
    tally.lost += 1;
    return;
  }
  tally.latency_total = checked_time_add(tally.latency_total, latency);
  tally.latency_max = std::max(tally.latency_max, latency);
  tally.delivered += 1;
}

void record_uplink_wait(TaskTally& tally, sim::Time wait) { add_queue_wait(tally, 0, wait, true); }

void record_downlink_wait(TaskTally& tally, sim::Time uplink_wait, sim::Time wait) {
  add_queue_wait(tally, uplink_wait, wait, false);
}

double mean_queue_wait_s(const TaskTally& tally) {
  if (tally.queued == 0) return 0.0;
  return sim::to_seconds(tally.queue_wait_total) / static_cast<double>(tally.queued);
}

double mean_latency_s(const TaskTally& tally) {
  if (tally.delivered == 0) return 0.0;
  return sim::to_seconds(tally.latency_total) / static_cast<double>(tally.delivered);
}

}  // namespace mite::energy
