#include "scenarios/tasks/placement_task.hpp"

#include <algorithm>

namespace mite::scenarios {

PlacementTask::PlacementTask(std::string component, energy::PlacementPolicy policy, energy::AdaptiveRule rule)
    : component_(std::move(component)), policy_(policy), rule_(rule) {}

energy::Placement PlacementTask::invoke(sim::Scheduler& scheduler, const energy::TaskWork& work, const RobotResources& robot,
                                        const std::function<void()>& after_charge, ResultCallback on_result) {
  const sim::Time now = scheduler.now();
  const auto estimates = energy::estimate_placements(component_, work, *robot.account, *robot.processor, *robot.radio,
                                                     *robot.base_station);
  const energy::PlacementConditions conditions{robot.account->battery_fraction(), /*link_up=*/true};
  // On a shared channel the offload would first wait out the backlog ahead of its uplink: the
  // rule decides on that latency (the downlink's wait is not known yet and counts as none).
  energy::PlacementEstimates decision = estimates;
  if (robot.channel) decision.offload.latency += robot.channel->backlog(now);
  const energy::Placement placement = energy::choose_placement(policy_, rule_, conditions, decision);
  energy::record_invocation(tally_, placement, estimates);

  // Drop finished events from the in-flight list so it stays as short as the work in flight.
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(), [&](const sim::EventId& id) { return !scheduler.is_pending(id); }),
                 pending_.end());
  energy::TaskTally* tally = &tally_;
  energy::EnergyAccount* account = robot.account;
  // Every charge for the task goes through here, so the tally's `paid` is what the ledger booked.
  const auto pay = [tally, account](sim::Time at, const auto& usage) { energy::record_paid(*tally, account->charge(at, usage)); };
  if (placement == energy::Placement::onboard) {
    if (!estimates.onboard.usages.empty()) pay(now, estimates.onboard.usages);
    after_charge();
    if (robot.account->depleted()) return placement;  // the charge emptied the battery: no result
    const sim::Time latency = estimates.onboard.latency;
    pending_.push_back(scheduler.schedule_at(now + latency, [tally, on_result, latency] {
      energy::record_result(*tally, true, latency);
      on_result(energy::Placement::onboard, latency, true);
    }));
  } else {
    // What really goes on the air: the frames of every attempt, retransmissions included.
    const robots::Transmission up = robots::transmit(*robot.radio, work.input_bits, *robot.radio_loss);
    const robots::Transmission down = up.delivered ? robots::transmit(*robot.radio, work.output_bits, *robot.radio_loss)
                                                   : robots::Transmission{};
    energy::Usage uplink = estimates.offload.uplink;
    uplink.count = up.bits_sent;
    energy::Usage downlink = estimates.offload.downlink;
    downlink.count = down.bits_sent;
    // Retransmitted bits take air time at the sender's overhead, as the first ones do.
    const auto retry_time = [&](const robots::Transmission& t, std::int64_t first_try_bits, double overhead) {
      const std::int64_t extra = t.bits_sent - first_try_bits;
      return extra > 0 ? sim::duration_for(energy::bits_on_air(extra, overhead), robot.radio->bitrate_bps) : sim::Time{0};
    };
    const sim::Time up_retry = retry_time(up, energy::frame_bits(work.input_bits, *robot.radio), robot.account->prices().networking_overhead);
    const sim::Time down_retry =
        retry_time(down, energy::frame_bits(work.output_bits, *robot.radio), robot.base_station->prices.networking_overhead);
    const sim::Time latency = estimates.offload.latency + up_retry + down_retry;
    pay(now, uplink);
    after_charge();
    if (robot.account->depleted()) return placement;
    const bool delivered = up.delivered && down.delivered;
    const auto deliver = [=, &scheduler](sim::Time total_latency) {
      return [=, &scheduler] {
        if (downlink.count > 0) pay(scheduler.now(), downlink);
        after_charge();
        // Receiving it emptied the battery: the robot stopped before its software had the result.
        if (account->depleted()) return;
        energy::record_result(*tally, delivered, total_latency);
        on_result(energy::Placement::offload, total_latency, delivered);
      };
    };
    if (!robot.channel) {
      pending_.push_back(scheduler.schedule_at(now + latency, deliver(latency)));
      return placement;
    }
    // Shared channel: each direction holds it for its air time, retransmissions included.
    const sim::Time up_air = sim::duration_for(estimates.offload.uplink_bits_on_air, robot.radio->bitrate_bps) + up_retry;
    const sim::Time up_wait = robot.channel->request(now, up_air).wait;
    energy::record_uplink_wait(tally_, up_wait);
    const bool downlink_on_air = up.delivered && estimates.offload.downlink_bits_on_air > 0;
    if (!downlink_on_air) {
      pending_.push_back(scheduler.schedule_at(now + latency + up_wait, deliver(latency + up_wait)));
      return placement;
    }
    const sim::Time down_air = sim::duration_for(estimates.offload.downlink_bits_on_air, robot.radio->bitrate_bps) + down_retry;
    // The base station asks for the downlink slot when its result is ready.
    const sim::Time ready = now + up_wait + (latency - estimates.offload.downlink_time - down_retry);
    robots::SharedChannel* channel = robot.channel;
    pending_.push_back(scheduler.schedule_at(ready, [=, this, &scheduler] {
      const sim::Time down_wait = channel->request(scheduler.now(), down_air).wait;
      energy::record_downlink_wait(*tally, up_wait, down_wait);
      const sim::Time wait = up_wait + down_wait;
      pending_.push_back(scheduler.schedule_at(now + latency + wait, deliver(latency + wait)));
    }));
  }
  return placement;
}

void PlacementTask::cancel_pending(sim::Scheduler& scheduler) {
  for (const auto& id : pending_) scheduler.cancel(id);
  pending_.clear();
}

}  // namespace mite::scenarios
