#include "user_tasks.hpp"

#include <stdexcept>

#include "scenarios/run/run_state.hpp"

namespace mite::python {

std::shared_ptr<Submission> UserTasks::submit(scenarios::RunState& run, std::size_t robot, const std::string& name,
                                              const energy::TaskWork& work, energy::PlacementPolicy policy,
                                              const energy::AdaptiveRule& rule) {
  scenarios::RobotRun& r = run.robots.at(robot);
  if (!r.alive) throw std::invalid_argument("robot \"" + r.config->name + "\" is out of energy: it computes nothing more");
  auto& task = tasks_[{robot, name}];
  if (!task) task = std::make_unique<scenarios::PlacementTask>(name, policy, rule);
  auto submission = std::make_shared<Submission>();
  submission->submitted_ns = run.scheduler.now();
  scenarios::RunState* state = &run;
  std::weak_ptr<Submission> handle = submission;
  submission->placement = task->invoke(
      run.scheduler, work, r.resources(run.config->base_station), [state, &r] { scenarios::reschedule_depletion(*state, r); },
      [state, &r, handle](energy::Placement, sim::Time, bool delivered) {
        const auto s = handle.lock();
        if (!s || !r.alive) return;
        s->arrived = true;
        s->delivered = delivered;
        s->arrived_ns = state->scheduler.now();
      });
  return submission;
}

}  // namespace mite::python
