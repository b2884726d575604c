#pragma once
// The one placement machinery every offloadable task uses (the generic workload now; the
// autonomy tasks later): each invocation is priced on board and offloaded, the policy chooses,
// the robot pays what the chosen placement costs when it pays it (compute and uplink at the
// start, downlink on arrival), and the result is delivered as an event after the latency.
// Offloaded transfers go through the robot's radio: lost packets are retransmitted, and the
// retransmitted bits cost energy and air time like the first ones. On a shared channel, the
// uplink asks for its slot when the invocation starts and the downlink when the base station
// has the result; each waits for the transfers granted before it.
#include <functional>
#include <string>
#include <vector>

#include "energy/account.hpp"
#include "energy/placement.hpp"
#include "energy/task_tally.hpp"
#include "robots/radio.hpp"
#include "robots/shared_channel.hpp"
#include "sim/event_queue.hpp"
#include "sim/random.hpp"

namespace mite::scenarios {

// What a task needs to know about the robot that runs it.
struct RobotResources {
  energy::EnergyAccount* account;  // bound to the robot's prices: estimates and charges alike
  const sim::ProcessorParams* processor;
  const energy::BaseStation* base_station;
  // Its link rates time the transfers; its loss and retries decide what really goes on the air.
  const robots::RadioParams* radio;
  sim::RandomStream* radio_loss;
  // The base station's shared channel, or null for a private link: with one, every transfer
  // waits for its slot (FIFO over all robots) and the adaptive rule sees the wait ahead.
  robots::SharedChannel* channel;
};

class PlacementTask {
 public:
  // `delivered` is false when a transfer exhausted its retries: the result never arrives, and
  // the callback says so at the time it would have. A result cut off by the battery emptying
  // (or still in flight at the end) never calls back. The tally counts both kinds, and books
  // as paid exactly what the account booked for the task.
  using ResultCallback = std::function<void(energy::Placement placement, sim::Time latency, bool delivered)>;

  PlacementTask(std::string component, energy::PlacementPolicy policy, energy::AdaptiveRule rule);

  // Starts one invocation of `work` now. `after_charge` runs right after any energy was booked
  // (the runner re-predicts the battery's depletion there); `on_result` runs when the result is
  // available.
  energy::Placement invoke(sim::Scheduler& scheduler, const energy::TaskWork& work, const RobotResources& robot,
                           const std::function<void()>& after_charge, ResultCallback on_result);
  // Drops every result still in flight (the robot stopped).
  void cancel_pending(sim::Scheduler& scheduler);

  const std::string& component() const { return component_; }
  energy::PlacementPolicy policy() const { return policy_; }
  const energy::TaskTally& tally() const { return tally_; }

 private:
  std::string component_;
  energy::PlacementPolicy policy_;
  energy::AdaptiveRule rule_;
  energy::TaskTally tally_;
  std::vector<sim::EventId> pending_;
};

}  // namespace mite::scenarios
