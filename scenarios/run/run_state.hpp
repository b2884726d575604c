#pragma once
// The dynamic data of one run (MuJoCo's "data"), built from the immutable config by the event
// loop (run/runner.cpp): the world, each robot's devices, energy account and tasks, and what a
// task sees of them (TaskHost, a TaskContext).
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "energy/account.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "robots/altimeter.hpp"
#include "robots/imu.hpp"
#include "robots/shared_channel.hpp"
#include "scenarios/config/config.hpp"
#include "scenarios/run/kitti_export.hpp"
#include "scenarios/run/robot_model.hpp"
#include "scenarios/run/scene_builder.hpp"
#include "scenarios/run/stage_profile.hpp"
#include "scenarios/tasks/placement_task.hpp"
#include "scenarios/tasks/task.hpp"
#include "sim/event_queue.hpp"
#include "sim/output_file.hpp"
#include "sim/trace.hpp"
#include "sim/world.hpp"

namespace mite::scenarios {

struct RunState;
struct RobotRun;

// What one task sees of its robot and the run.
class TaskHost final : public TaskContext {
 public:
  TaskHost(RunState& run, RobotRun& robot, std::size_t task_index);
  sim::Time now() const override;
  const std::string& robot_name() const override;
  const render::Image& frame() const override;
  const Eigen::Isometry3d& camera_pose() const override;
  const robots::CameraMount& camera_mount() const override;
  sim::BodyState body_state() const override;
  bool some_card_can_cover(std::int64_t min_pixels) const override;
  const render::LabelImage& labels() const override;
  energy::Placement invoke(const energy::TaskWork& work, PlacementTask::ResultCallback on_result) override;
  void record(std::string_view kind, std::initializer_list<double> values) override;
  void deliver_pose(sim::Time measured_at, const Eigen::Isometry3d& world_from_body, bool updated) override;
  void deliver_answer(const ClassAnswer& answer) override;
  void set_feedback(const estimate::EstimatedState& state) override;
  estimate::StateAt estimate_at(sim::Time t) const override;
  void command(const MotionCommand& command) override;
  std::int64_t bumps() const override;
  double battery_left_j() const override;
  std::vector<double> energy_spent_by_category_j() const override;
  std::optional<sim::Time> depleted_at() const override;
  void share_card(const SharedCard& card) override;
  void done() override;

 private:
  RunState& run_;
  RobotRun& robot_;
  std::size_t index_;   // of its PlacementTask in RobotRun::tasks
  std::string source_;  // ROBOT/TASK, its records' source in the trace
  bool done_ = false;
};

// One of a robot's tasks: its kind, its state, and its view of the run.
struct TaskSlot {
  const TaskKind* kind = nullptr;
  std::unique_ptr<Task> task;
  std::unique_ptr<TaskHost> host;
};

// One robot's run state: its model in the world, devices, energy account and tasks.
struct RobotRun {
  const RobotConfig* config = nullptr;
  std::unique_ptr<RobotModel> model;
  sim::BodyIndex body = 0;
  std::unique_ptr<energy::EnergyAccount> account;
  std::optional<robots::Imu> imu;
  std::optional<robots::Altimeter> altimeter;
  std::unique_ptr<sim::RandomStream> radio_loss;
  std::map<std::string, energy::Femtojoules> work_charged;  // per actuator, to charge only what is new
  std::optional<render::CameraState> camera;
  render::Image frame;  // the latest exposure, noisy, as the robot's software sees it
  Eigen::Isometry3d frame_pose = Eigen::Isometry3d::Identity();  // world from camera at that exposure
  std::int64_t exposures = 0;
  std::int64_t pixels_read = 0;
  std::uint64_t last_frame_hash = 0;
  render::LabelImage labels;  // the label pass of the latest exposure, when a task wanted it
  std::vector<PlacementTask> tasks;  // one per configured task, in order: placement and tally
  PlacementTask share{"radio/share", energy::PlacementPolicy::offload, energy::AdaptiveRule{}};  // cards sent to the swarm
  std::vector<TaskSlot> task_slots;  // the same tasks' kinds and run states
  std::vector<sim::ProcessId> task_processes;
  sim::EventId depletion_event;
  // energy_NAME.csv, written while the run lasts so that memory stays flat in simulated time.
  std::optional<sim::OutputFile> energy_csv;
  bool alive = true;
  // The feedback its mission last gave its controllers (its estimate); none with state_source
  // "truth" or no mission. Kept for observers (the Python module): the run never reads it.
  std::optional<estimate::EstimatedState> feedback;
  // Commands come from outside the run (the Python module's robot.take_control()): its tasks'
  // commands are dropped, they go on estimating, mapping and charging their work.
  bool external_commands = false;
  robots::SharedChannel* channel = nullptr;  // the base station's shared channel, if the scenario has one

  RobotResources resources(const energy::BaseStation& base) {
    return RobotResources{account.get(), &config->processor, &base, &config->radio, radio_loss.get(), channel};
  }
};

struct RunState {
  const ScenarioConfig* config = nullptr;
  sim::Scheduler scheduler;
  sim::Trace trace;
  std::unique_ptr<sim::World> world;
  std::vector<RobotRun> robots;
  std::optional<StaticScene> static_scene;  // built when any robot has a camera
  render::Scene scene;                      // reused by every exposure
  std::vector<sim::BodyIndex> robot_bodies;
  std::string frames_dir;                   // frames/ in the run's staging folder
  std::optional<KittiExport> kitti;         // /outputs/kitti
  std::optional<robots::SharedChannel> channel;  // /base_station/channel/shared
  StageProfile* profile = nullptr;               // --profile: wall time by stage, else null
  // Sees every IMU sample as it is taken (the Python module keeps them for its user); it must not
  // touch the run, whose results do not depend on it. Empty in a plain run.
  std::function<void(const RobotRun&, const robots::ImuSample&)> imu_observer;
  // Tasks of kinds that end the run (TaskKind::ends_run) not done yet; the run stops at the
  // event that brings it to 0.
  std::int64_t tasks_to_finish = 0;
  bool tasks_finished = false;  // tasks_to_finish came down to 0: the run is over
  // Runs after every periodic task's run (the Python module reads a mission's state there, when
  // the task has just booked the energy up to now); it must not touch the run. Empty in a plain run.
  std::function<void(RobotRun&, TaskSlot&)> task_observer;
};

// The battery's depletion is an event at the exact nanosecond the current draws empty it;
// every charge or draw change moves that instant, so it is predicted again after each.
void reschedule_depletion(RunState& run, RobotRun& robot);

}  // namespace mite::scenarios
