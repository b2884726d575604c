#include "scenarios/run/run_state.hpp"

#include <algorithm>
#include <limits>

#include "energy/units.hpp"
#include "render/coverage_bound.hpp"
#include "scenarios/run/priorities.hpp"

namespace mite::scenarios {

void reschedule_depletion(RunState& run, RobotRun& robot) {
  run.scheduler.cancel(robot.depletion_event);
  robot.depletion_event = {};
  if (!robot.alive) return;
  const auto at = robot.account->depletion_time();
  if (!at) return;
  const sim::Time when = std::max(*at, run.scheduler.now());
  robot.depletion_event = run.scheduler.schedule_at(when, [&robot, when] { robot.account->advance(when); }, kPriorityPhysics);
}

TaskHost::TaskHost(RunState& run, RobotRun& robot, std::size_t task_index)
    : run_(run), robot_(robot), index_(task_index), source_(robot.config->name + "/" + robot.config->tasks[task_index].name) {}

sim::Time TaskHost::now() const { return run_.scheduler.now(); }
const std::string& TaskHost::robot_name() const { return robot_.config->name; }
const render::Image& TaskHost::frame() const { return robot_.frame; }
const Eigen::Isometry3d& TaskHost::camera_pose() const { return robot_.frame_pose; }
const robots::CameraMount& TaskHost::camera_mount() const { return robot_.config->camera->mount; }
sim::BodyState TaskHost::body_state() const { return run_.world->body_state(robot_.body); }
const render::LabelImage& TaskHost::labels() const { return robot_.labels; }

// A card is a primitive with a class; run.scene is composed for this robot's latest exposure.
bool TaskHost::some_card_can_cover(std::int64_t min_pixels) const {
  const auto& camera = robot_.config->camera->config.camera;
  for (const auto& p : run_.scene.primitives)
    if (p.class_id > 0 && static_cast<std::int64_t>(render::max_pixels_covered(p, camera, robot_.frame_pose)) >= min_pixels)
      return true;
  return false;
}

energy::Placement TaskHost::invoke(const energy::TaskWork& work, PlacementTask::ResultCallback on_result) {
  return robot_.tasks[index_].invoke(run_.scheduler, work, robot_.resources(run_.config->base_station),
                                     [this] { reschedule_depletion(run_, robot_); }, std::move(on_result));
}

void TaskHost::record(std::string_view kind, std::initializer_list<double> values) {
  run_.trace.record(run_.scheduler.now(), source_, kind, values);
}

void TaskHost::deliver_pose(sim::Time measured_at, const Eigen::Isometry3d& world_from_body, bool updated) {
  for (auto& slot : robot_.task_slots) slot.task->on_pose(*slot.host, measured_at, world_from_body, updated);
}

void TaskHost::deliver_answer(const ClassAnswer& answer) {
  for (auto& slot : robot_.task_slots) slot.task->on_answer(*slot.host, answer);
}

void TaskHost::set_feedback(const estimate::EstimatedState& state) {
  robot_.feedback = state;
  robot_.model->set_feedback(state);
}

estimate::StateAt TaskHost::estimate_at(sim::Time t) const {
  for (const auto& slot : robot_.task_slots)
    if (estimate::StateAt at = slot.task->estimate_at(t); at.state) return at;
  return {};
}

void TaskHost::command(const MotionCommand& command) {
  if (!robot_.external_commands) robot_.model->command(command);
}
std::int64_t TaskHost::bumps() const { return robot_.model->bumps(); }

double TaskHost::battery_left_j() const {
  if (!robot_.account->has_battery()) return std::numeric_limits<double>::infinity();
  robot_.account->advance(run_.scheduler.now());
  return energy::joules_from_femtojoules(robot_.account->remaining());
}

std::vector<double> TaskHost::energy_spent_by_category_j() const {
  robot_.account->advance(run_.scheduler.now());
  std::vector<double> out;
  for (auto c : energy::kAllCategories) out.push_back(energy::joules_from_femtojoules(robot_.account->ledger().category_total(c)));
  return out;
}

std::optional<sim::Time> TaskHost::depleted_at() const { return robot_.account->depleted_at(); }

namespace {

// The base station's broadcast of `card` reaches `robot`: a robot that takes shared cards pays
// the reception on its own radio (the broadcast's frame bits at its rx price, radio/rx) and
// then has the card, unless paying for it emptied its battery.
void receive_shared_card(RunState& run, RobotRun& robot, const SharedCard& card) {
  const bool takes = std::any_of(robot.task_slots.begin(), robot.task_slots.end(),
                                 [](const TaskSlot& slot) { return slot.task->takes_shared_cards(); });
  if (!takes) return;
  robot.account->charge(run.scheduler.now(), energy::radio_rx_usage(energy::frame_bits(kSharedCardBits, robot.config->radio)));
  reschedule_depletion(run, robot);
  if (robot.account->depleted()) return;
  for (auto& slot : robot.task_slots) slot.task->on_shared_card(*slot.host, card);
}

}  // namespace

void TaskHost::share_card(const SharedCard& card) {
  energy::TaskWork message;
  message.input_bits = kSharedCardBits;
  message.output_bits = kSharedCardBits;
  RunState* run = &run_;
  const RobotRun* sender = &robot_;
  robot_.share.invoke(run_.scheduler, message, robot_.resources(run_.config->base_station), [this] { reschedule_depletion(run_, robot_); },
                      [run, sender, card](energy::Placement, sim::Time, bool delivered) {
                        if (!delivered) return;
                        for (auto& other : run->robots)
                          if (&other != sender && other.alive) receive_shared_card(*run, other, card);
                      });
}

void TaskHost::done() {
  if (done_ || !robot_.task_slots[index_].kind->ends_run) return;
  done_ = true;
  if (--run_.tasks_to_finish > 0) return;
  run_.tasks_finished = true;
  run_.scheduler.stop();
}

}  // namespace mite::scenarios
