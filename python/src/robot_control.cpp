#include "robot_control.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "scenarios/run/run_state.hpp"

namespace mite::python {
namespace {

// After every other event at the same time: a command given from Python between steps at t
// comes after all of t's events too.
constexpr int kPriorityExternalCommand = std::numeric_limits<int>::max();

// A cruise speed the controllers take (the mission's speed_m_s range).
constexpr double kMaxSpeedMS = 100.0;

// The mission's report(), which its row in report.json comes from, reads nothing but the task's
// own log: it writes no file and exports no trajectory.
class NoOutputs final : public scenarios::TaskOutputs {
 public:
  explicit NoOutputs(const std::string& robot) : robot_(robot) {}
  const std::string& robot_name() const override { return robot_; }
  void write_file(const std::string& name, const std::string&) override {
    throw std::logic_error("a mission observation writes no file (" + name + ")");
  }
  std::optional<std::pair<std::string, std::string>> kitti_estimate(const std::string&, const navigate::Trajectory&) override {
    return std::nullopt;
  }

 private:
  const std::string& robot_;
};

bool is_mission(const scenarios::TaskSlot& slot) { return slot.kind->name == "mission"; }

std::string where(std::size_t robot) { return "/robots/" + std::to_string(robot); }

}  // namespace

RobotControl::RobotControl(scenarios::RunState& run)
    : run_(run), missions_(run.robots.size(), nullptr), mission_at_(run.robots.size(), 0) {
  run_.task_observer = [this](scenarios::RobotRun& robot, scenarios::TaskSlot& slot) {
    // The mission's report reads the battery, which books the constant draws up to now: only
    // when its run just did so (booked up to now) is that read free of effects on the run.
    if (!is_mission(slot) || robot.account->booked_until() != run_.scheduler.now()) return;
    const auto index = static_cast<std::size_t>(&robot - run_.robots.data());
    NoOutputs outputs(robot.config->name);
    missions_[index] = slot.task->report(outputs);
    mission_at_[index] = run_.scheduler.now();
  };
}

scenarios::RobotRun& RobotControl::robot(std::size_t index) const {
  if (index >= run_.robots.size()) throw std::out_of_range("robot index " + std::to_string(index) + " out of range");
  return run_.robots[index];
}

std::string RobotControl::control(std::size_t index) const {
  const scenarios::RobotRun& r = robot(index);
  if (r.config->kind == "body") return "none";
  return r.config->control == scenarios::ControlMode::mission ? "mission" : "script";
}

bool RobotControl::driven_by_mission(std::size_t index) const {
  const scenarios::RobotRun& r = robot(index);
  if (r.external_commands) return false;
  for (const auto& slot : r.task_slots)
    if (is_mission(slot)) return true;
  return false;
}

void RobotControl::take_control(std::size_t index) {
  const std::string mode = control(index);
  if (mode != "mission")
    throw std::invalid_argument("robot \"" + robot(index).config->name + "\" is not in mission control (" + where(index) +
                                "/control is \"" + (mode == "none" ? "absent: a plain body takes no commands" : mode) +
                                "\"); only a robot with \"control\": \"mission\" takes commands");
  robot(index).external_commands = true;
}

void RobotControl::check_commandable(std::size_t index, const scenarios::MotionCommand& c) const {
  const std::string mode = control(index);
  const std::string& name = robot(index).config->name;
  if (mode == "none") throw std::invalid_argument("robot \"" + name + "\" is a plain body: it takes no commands");
  if (mode == "script")
    throw std::invalid_argument("robot \"" + name + "\" follows its script (" + where(index) +
                                "/control is \"script\"): set \"control\": \"mission\" to command it");
  if (driven_by_mission(index))
    throw std::invalid_argument("robot \"" + name + "\" is driven by its mission task (" + where(index) +
                                "/tasks): call take_control() first; the mission then estimates, maps and finds, "
                                "and its own commands are dropped");
  if (!std::isfinite(c.goal_m.x()) || !std::isfinite(c.goal_m.y()))
    throw std::invalid_argument("goal: expected two finite numbers (metres)");
  if (!std::isfinite(c.speed_m_s) || c.speed_m_s <= 0 || c.speed_m_s > kMaxSpeedMS)
    throw std::invalid_argument("speed: expected a number in (0, 100] m/s");
  if (c.yaw_rad && !std::isfinite(*c.yaw_rad)) throw std::invalid_argument("yaw: expected a finite number (radians)");
}

void RobotControl::apply(scenarios::RobotRun& r, const scenarios::MotionCommand& c) {
  if (!r.alive) return;  // the battery is empty: actuators off for good
  r.model->command(c);
  run_.trace.record(run_.scheduler.now(), r.config->name, "command",
                    {c.hold ? 1.0 : 0.0, c.goal_m.x(), c.goal_m.y(), c.speed_m_s, c.yaw_rad ? 1.0 : 0.0, c.yaw_rad.value_or(0.0)});
}

void RobotControl::command(std::size_t index, const scenarios::MotionCommand& c) {
  check_commandable(index, c);
  apply(robot(index), c);
}

void RobotControl::schedule(std::size_t index, std::int64_t at_ns, const scenarios::MotionCommand& c) {
  check_commandable(index, c);
  if (at_ns < run_.scheduler.now()) throw std::invalid_argument("t: before the simulation's time");
  scenarios::RobotRun* r = &robot(index);
  run_.scheduler.schedule_at(at_ns, [this, r, c] { apply(*r, c); }, kPriorityExternalCommand);
}

bool RobotControl::depleted(std::size_t index) const { return robot(index).account->depleted_at().has_value(); }
double RobotControl::battery_fraction(std::size_t index) const { return robot(index).account->battery_fraction(); }

const std::optional<estimate::EstimatedState>& RobotControl::estimated(std::size_t index) const { return robot(index).feedback; }

}  // namespace mite::python
