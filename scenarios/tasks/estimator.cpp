// The estimator task (docs/TASKS.md, "estimator"): the robot's state estimate for a robot with no
// mission, the one a mission keeps (tasks/mission_estimate.*) on its own. It propagates every
// IMU sample, corrects the height with every altimeter reading and the pose with every
// visual-odometry pose delivered to the robot, and hands the result to the robot's controllers
// as their feedback: with "control": "mission", whatever commands the robot (a Python policy
// through mite.Simulation) is flown on the estimate, never on the truth.
//
// Counting rule: the estimator's op counts (autonomy/estimate, and the range-to-height and pose
// difference of tasks/mission_estimate.cpp) since the last period, charged as one on-board
// invocation per period, as the mission charges its own.
#include <algorithm>

#include "scenarios/tasks/mission_estimate.hpp"
#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {
namespace {

void read_estimator(ObjectReader& task, TaskReadContext&, TaskConfig& config) {
  EstimatorSettings settings;
  read_estimator_keys(task, settings);
  config.settings = settings;
}

void link_estimator(TaskConfig& task, const RobotConfig& robot, const std::string& path, Problems& problems) {
  auto& settings = std::any_cast<EstimatorSettings&>(task.settings);
  settings.ground_robot = robot.kind == "rig" || robot.kind == "walker";
  if (task.policy != energy::PlacementPolicy::onboard)
    problems.add(path + "/placement", "the estimator feeds the robot's own controllers: expected \"onboard\"");
  if (!robot.imu) problems.add(path + "/kind", "an estimator propagates the robot's IMU (set /robots/N/imu/enabled to true)");
  const auto count = [&](const char* kind) {
    return std::count_if(robot.tasks.begin(), robot.tasks.end(), [&](const TaskConfig& t) { return t.kind == kind; });
  };
  if (count("mission") > 0)
    problems.add(path + "/kind", "the robot's mission keeps its own estimator (its /estimator keys): remove this task");
  if (count("estimator") > 1) problems.add(path + "/kind", "a robot has at most one estimator");
}

class EstimatorTask : public Task {
 public:
  explicit EstimatorTask(const TaskConfig& config) : estimate_(std::any_cast<const EstimatorSettings&>(config.settings)) {
    log_.task = config.name;
  }

  void on_imu(TaskContext& c, const robots::ImuSample& s, const Eigen::Vector3d& gravity) override {
    start(c);
    ops_ += estimate_.add_imu(s, gravity);
    ++log_.imu_samples;
    c.set_feedback(estimate_.feedback(c.body_state()));
  }

  void on_altimeter(TaskContext& c, const robots::AltimeterReading& reading) override {
    start(c);
    ops_ += estimate_.add_altimeter(reading);
    ++log_.altimeter_readings;
    c.set_feedback(estimate_.feedback(c.body_state()));
  }

  void on_pose(TaskContext& c, sim::Time measured_at, const Eigen::Isometry3d& world_from_body, bool updated) override {
    start(c);
    ops_ += estimate_.add_pose(measured_at, world_from_body, updated);
    ++log_.poses;
    c.set_feedback(estimate_.feedback(c.body_state()));
  }

  estimate::StateAt estimate_at(sim::Time t) const override { return estimate_.replayed_at(t); }

  // Trace: "estimate" (estimated x, y, z and the distance to the true position, for scoring).
  void run(TaskContext& c) override {
    start(c);
    energy::TaskWork work;
    work.compute = ops_;
    ops_ = {};
    c.invoke(work, [](energy::Placement, sim::Time, bool) {});
    const Eigen::Vector3d estimated = estimate_.feedback(c.body_state()).position_m;
    c.record("estimate", {estimated.x(), estimated.y(), estimated.z(), (estimated - c.body_state().pose.position).norm()});
  }

  nlohmann::json report(TaskOutputs&) const override {
    nlohmann::json row = {{"task", log_.task},
                          {"imu_samples", log_.imu_samples},
                          {"altimeter_readings", log_.altimeter_readings},
                          {"poses", log_.poses},
                          {"position_error_m", nullptr},
                          {"height_error_m", nullptr}};
    if (context_) {
      const sim::BodyState truth = context_->body_state();
      const Eigen::Vector3d error = estimate_.feedback(truth).position_m - truth.pose.position;
      row["position_error_m"] = error.norm();
      row["height_error_m"] = std::abs(error.z());
    }
    return row;
  }

 private:
  void start(TaskContext& c) {
    if (context_) return;
    context_ = &c;
    estimate_.start(c.body_state());
  }

  struct Log {
    std::string task;
    std::int64_t imu_samples = 0, altimeter_readings = 0, poses = 0;
  };
  MissionEstimate estimate_;
  sim::OpCounts ops_;
  Log log_;
  TaskContext* context_ = nullptr;
};

}  // namespace

TaskKind task_kind_estimator() {
  return {.name = "estimator", .trigger = TaskTrigger::period, .report_section = "estimator", .needs_labels = false,
          .stage = std::nullopt, .read = read_estimator, .make = make_task<EstimatorTask>, .link = link_estimator,
          .ends_run = false};
}

}  // namespace mite::scenarios
