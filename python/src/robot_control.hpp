#pragma once
// What the Python user does to and reads of a robot in mission control (docs/ROBOTS.md,
// "Mission control"): commands now or at a later simulated time (the replay a benchmark compares
// a Python policy with), taking the commands over from the robot's mission task, the mission's
// feedback state (its estimate) and the mission's report row as of its latest control period.
//
// A command given between steps at time t is applied after every event at t, before the next
// physics step; a command scheduled for t in C++ runs as the last event at t. So the same
// commands at the same times give the same bits either way. Each is recorded in the trace.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/estimate/state_estimator.hpp"
#include "scenarios/run/robot_model.hpp"

namespace mite::scenarios {
struct RunState;
struct RobotRun;
}  // namespace mite::scenarios

namespace mite::python {

class RobotControl {
 public:
  // Watches the run's mission tasks (RunState::task_observer); `run` must outlive it.
  explicit RobotControl(scenarios::RunState& run);

  // "script", "mission" or "none" (a plain body).
  std::string control(std::size_t robot) const;
  // The robot's mission task drives it (its commands win until take_control).
  bool driven_by_mission(std::size_t robot) const;
  // From now on the mission task's commands are dropped; it goes on estimating, mapping, finding
  // and charging its work. Throws std::invalid_argument for a robot not in mission control.
  void take_control(std::size_t robot);
  // Throws std::invalid_argument: not in mission control, driven by its mission, a command out
  // of range.
  void check_commandable(std::size_t robot, const scenarios::MotionCommand& command) const;
  // Applies it now (checked first: on a throw nothing changed). The caller has run every event
  // of the current time. A robot whose battery is empty ignores commands.
  void command(std::size_t robot, const scenarios::MotionCommand& command);
  // The same command applied at `at_ns` (not before now), as the last event at that time.
  void schedule(std::size_t robot, std::int64_t at_ns, const scenarios::MotionCommand& command);

  // The feedback the mission last gave the robot's controllers; none without an estimator.
  const std::optional<estimate::EstimatedState>& estimated(std::size_t robot) const;
  // robots[].mission of report.json as it stood after the mission's latest control period (its
  // end or depletion not yet final), and that period's time; null before the first one.
  const nlohmann::json& mission(std::size_t robot) const { return missions_.at(robot); }
  std::int64_t mission_at_ns(std::size_t robot) const { return mission_at_.at(robot); }
  bool depleted(std::size_t robot) const;  // the battery is empty
  double battery_fraction(std::size_t robot) const;  // as booked; 1 for an unlimited supply

 private:
  scenarios::RobotRun& robot(std::size_t index) const;
  void apply(scenarios::RobotRun& robot, const scenarios::MotionCommand& command);

  scenarios::RunState& run_;
  std::vector<nlohmann::json> missions_;
  std::vector<std::int64_t> mission_at_;
};

}  // namespace mite::python
