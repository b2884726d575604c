#pragma once
// A task kind is one file, tasks/KIND.cpp (docs/TASKS.md "Adding a task kind"): how its keys
// are read, what it does when it runs, how its work is counted, and its rows of report.json.
// It sees the run only through a TaskContext: the time, the robot's sensors and latest frame,
// its energy account through the placement machinery, and delivering a result at a time. The
// event loop (run/) schedules it (on its period, or on every camera frame) and owns the rest.
#include <any>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "autonomy/estimate/state_estimator.hpp"
#include "autonomy/navigate/trajectory.hpp"
#include "energy/usage.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "robots/altimeter.hpp"
#include "robots/imu.hpp"
#include "scenarios/config/config.hpp"
#include "scenarios/config/json_reader.hpp"
#include "scenarios/config/read_cards.hpp"
#include "scenarios/run/robot_model.hpp"
#include "scenarios/run/stage_profile.hpp"
#include "scenarios/tasks/placement_task.hpp"

namespace mite::scenarios {

class InputFiles;

// A classifier's answer as the robot receives it (the classify task hands it to the robot's other
// tasks when the placement delivers it): the frame's time, the class, its probability and where
// the card was in that frame (inclusive pixel box). Never the true class.
struct ClassAnswer {
  sim::Time frame_time = 0;
  int class_id = -1;
  double confidence = 0;
  int u_min = 0, v_min = 0, u_max = 0, v_max = 0;
};

// A card one robot found, as another receives it from the base station (a swarm's mission).
struct SharedCard {
  std::string from;  // the robot that found it
  sim::Time found_at = 0;
  int class_id = -1;
  Eigen::Vector3d position_m{0, 0, 0};  // in the finder's estimated frame
};
// A shared card on the air: the class (8 bits), the position (3 x 32-bit floats), the time
// (64 bits) and the sender (8 bits).
constexpr std::int64_t kSharedCardBits = 8 + 3 * 32 + 64 + 8;

// What a task may see and do while it runs. One per task, alive for the whole run, so a result
// callback may keep it.
class TaskContext {
 public:
  virtual ~TaskContext() = default;
  virtual sim::Time now() const = 0;
  virtual const std::string& robot_name() const = 0;
  // The robot's latest exposure, noisy, as its software sees it; where its camera really was
  // then (world from camera body), and how the camera sits on the body.
  virtual const render::Image& frame() const = 0;
  virtual const Eigen::Isometry3d& camera_pose() const = 0;
  virtual const robots::CameraMount& camera_mount() const = 0;
  // The robot's true state now (a dead-reckoning estimator starts from it).
  virtual sim::BodyState body_state() const = 0;
  // Whether any card could cover `min_pixels` of this frame (an upper bound, never an estimate:
  // when false, the label pass would find no such card, so it need not be made).
  virtual bool some_card_can_cover(std::int64_t min_pixels) const = 0;
  // The label pass of this frame (made when a task wanted it: Task::wants_labels), exact on
  // every card's pixels; it is drawn only inside the cards' render::covered_box, so other
  // objects outside those boxes read as background.
  virtual const render::LabelImage& labels() const = 0;
  // Starts one invocation of `work` now through the task's placement (priced, charged, the
  // battery's depletion predicted again); `on_result` runs when its result arrives or is lost.
  virtual energy::Placement invoke(const energy::TaskWork& work, PlacementTask::ResultCallback on_result) = 0;
  // A trace record from ROBOT/TASK at the current time.
  virtual void record(std::string_view kind, std::initializer_list<double> values) = 0;

  // The closed loop (docs/MISSION.md). A result that arrived, handed to the robot's other tasks
  // (Task::on_pose, Task::on_answer): a pose of the body measured at `measured_at` (world from
  // body; `updated` false when VO could not recover the frame's motion and repeats its previous
  // pose), a classifier's answer.
  virtual void deliver_pose(sim::Time measured_at, const Eigen::Isometry3d& world_from_body, bool updated) = 0;
  virtual void deliver_answer(const ClassAnswer& answer) = 0;
  // The state the robot's controllers act on from now on, and where they steer it to.
  virtual void set_feedback(const estimate::EstimatedState& state) = 0;
  // The robot's state estimate at `t` as it knows it now (every correction since replayed into
  // it), from the task that keeps it (Task::estimate_at: the mission's); none without one.
  virtual estimate::StateAt estimate_at(sim::Time t) const = 0;
  virtual void command(const MotionCommand& command) = 0;
  // Contacts with obstacles the robot's body reported so far.
  virtual std::int64_t bumps() const = 0;
  // What the robot's ledger says now: the energy left in its battery (infinity without one), and
  // what it spent so far, in total and by category (energy::kAllCategories' order).
  virtual double battery_left_j() const = 0;
  virtual std::vector<double> energy_spent_by_category_j() const = 0;
  virtual std::optional<sim::Time> depleted_at() const = 0;
  // Sends `card` to every other robot through the base station: up on this robot's radio, the
  // base station's broadcast down (kSharedCardBits each way, charged to this robot as an
  // offloaded invocation of component radio/share; on a shared channel both wait for their
  // slots). Every other robot whose tasks take shared cards (Task::takes_shared_cards) receives
  // it (Task::on_shared_card) when it is delivered, and not if it is lost; each pays its own
  // reception then (radio/rx: the broadcast's frame bits at its own rx price).
  virtual void share_card(const SharedCard& card) = 0;
  // This task is done (a mission ended): the run ends when every task of a kind that
  // `ends_run` said so.
  virtual void done() = 0;
};

// What a task's report rows may write beside report.json.
class TaskOutputs {
 public:
  virtual ~TaskOutputs() = default;
  virtual const std::string& robot_name() const = 0;
  // A file in the run's output folder, written whole.
  virtual void write_file(const std::string& name, const std::string& contents) = 0;
  // With /outputs/kitti: writes `estimate` in the KITTI layout beside the camera's true poses and
  // returns {estimate file, ground-truth file}; without, nothing.
  virtual std::optional<std::pair<std::string, std::string>> kitti_estimate(const std::string& task,
                                                                            const navigate::Trajectory& estimate) = 0;
};

// A task's run state.
class Task {
 public:
  virtual ~Task() = default;
  // On the task's period, or on every camera frame (after the exposure was paid for).
  virtual void run(TaskContext& context) = 0;
  // Frame tasks of a kind that needs_labels: whether this frame is worth the label pass to it.
  // The pass is made when any of the robot's tasks wants it, before they run.
  virtual bool wants_labels(const TaskContext&) const { return false; }
  // Every IMU sample the robot's IMU takes (after the physics step that made it).
  virtual void on_imu(TaskContext&, const robots::ImuSample&, const Eigen::Vector3d& /*gravity_m_s2*/) {}
  // Every reading the robot's altimeter takes (after the IMU's sample of the same step).
  virtual void on_altimeter(TaskContext&, const robots::AltimeterReading&) {}
  // Another task of the robot delivered a result (TaskContext::deliver_pose, deliver_answer).
  virtual void on_pose(TaskContext&, sim::Time /*measured_at*/, const Eigen::Isometry3d& /*world_from_body*/, bool /*updated*/) {}
  virtual void on_answer(TaskContext&, const ClassAnswer&) {}
  // The robot's state estimate at `t`, if this task keeps one (TaskContext::estimate_at).
  virtual estimate::StateAt estimate_at(sim::Time) const { return {}; }
  // Another robot's card arrived (TaskContext::share_card). A robot's radio takes the base
  // station's broadcasts of cards (and pays for their reception) only when one of its tasks
  // takes them.
  virtual bool takes_shared_cards() const { return false; }
  virtual void on_shared_card(TaskContext&, const SharedCard&) {}
  // Its row in report.json's robots[].SECTION (TaskKind::report_section); null for none.
  virtual nlohmann::json report(TaskOutputs&) const { return nullptr; }
};

// What reading a task's own keys may use.
struct TaskReadContext {
  const ScenarioConfig& scenario;            // read so far: the world (obstacles, cards), not the robots
  const std::optional<CameraSetup>& camera;  // the robot's camera, if any
  InputFiles& files;                         // resolves and records the files a key names
  LoadedClassifiers& classifiers;            // classifier weights read so far (read_cards.hpp)
  Problems& problems;
};

enum class TaskTrigger {
  period,        // every /period_s from /phase_s
  camera_frame,  // every exposure of the robot's camera (the robot needs one)
};

struct TaskKind {
  std::string name;            // /robots/N/tasks/M/kind
  TaskTrigger trigger = TaskTrigger::period;
  std::string report_section;  // robots[].SECTION of report.json holds its rows; empty: none
  // Frame tasks that need the label pass run after the others, and after it.
  bool needs_labels = false;
  std::optional<Stage> stage;  // `mite run --profile` times its runs under this stage
  // Reads the kind's own keys of task object `task` into `config` (name, placement and, for
  // periodic kinds, period_s and phase_s are read by config/read_tasks.cpp).
  std::function<void(ObjectReader& task, TaskReadContext& context, TaskConfig& config)> read;
  std::function<std::unique_ptr<Task>(const TaskConfig& config)> make;
  // Checks the task against its robot once all of the robot's keys are read (the robot's other
  // tasks and devices); `path` is the task's JSON pointer. Optional.
  std::function<void(TaskConfig& config, const RobotConfig& robot, const std::string& path, Problems& problems)> link;
  // The run ends early when every task of such kinds called TaskContext::done().
  bool ends_run = false;
};

// TaskKind::make for a Task constructed from its config.
template <class T>
std::unique_ptr<Task> make_task(const TaskConfig& config) {
  return std::make_unique<T>(config);
}

// Every task kind, in the order a scenario's "kind" lists them (tasks/task_kinds.cpp).
const std::vector<TaskKind>& task_kinds();
// The kind named `name`; throws std::logic_error for a name no kind has (config validated it).
const TaskKind& task_kind(std::string_view name);

}  // namespace mite::scenarios
