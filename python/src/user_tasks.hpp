#pragma once
// The Python user's own computation, charged (robot.submit): each submission is one invocation
// of a scenarios::PlacementTask, the machinery the built-in tasks use, so it is priced on board
// and offloaded, placed by the policy, paid when paid, and delivered after its latency as an
// event. A submission cut off by the battery (the robot dead when it would arrive) never arrives.
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "energy/placement.hpp"
#include "scenarios/tasks/placement_task.hpp"

namespace mite::scenarios {
struct RunState;
}

namespace mite::python {

struct Submission {
  energy::Placement placement = energy::Placement::onboard;
  std::int64_t submitted_ns = 0;
  bool arrived = false;    // the result is available (delivered or lost)
  bool delivered = false;  // false with arrived: a transfer exhausted its retries
  std::int64_t arrived_ns = 0;
};

class UserTasks {
 public:
  // `name` is the task's component in the ledger; one PlacementTask per (robot, name), whose
  // policy and rule are those of its first submission.
  std::shared_ptr<Submission> submit(scenarios::RunState& run, std::size_t robot, const std::string& name,
                                     const energy::TaskWork& work, energy::PlacementPolicy policy, const energy::AdaptiveRule& rule);

 private:
  std::map<std::pair<std::size_t, std::string>, std::unique_ptr<scenarios::PlacementTask>> tasks_;
};

}  // namespace mite::python
