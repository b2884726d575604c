// The visual_odometry task: monocular VO (autonomy/navigate) on every camera frame, its scale
// from the camera's true motion, the robot's IMU, its state estimate or the floor at the
// camera's known height, each pose delivered through the
// placement machinery and, when it arrives, handed to the robot's other tasks as the body's
// world pose at the frame's time (the robot's state estimator). Counting rule: navigate::VoStepWork::ops() plus the inertial
// dead reckoning's MACs per IMU sample; the frame goes up, a 3x4 float pose comes back.
#include <algorithm>
#include <optional>

#include <opencv2/core.hpp>

#include "autonomy/navigate/inertial_odometry.hpp"
#include "autonomy/navigate/trajectory_metrics.hpp"
#include "autonomy/navigate/visual_odometry.hpp"
#include "render/camera.hpp"
#include "robots/camera_mount.hpp"
#include "scenarios/config/read_tasks.hpp"
#include "scenarios/tasks/mission_config.hpp"
#include "scenarios/tasks/mission_estimate.hpp"
#include "scenarios/tasks/numeric_guards.hpp"
#include "scenarios/tasks/task.hpp"
#include "scenarios/tasks/vo_metrics.hpp"

namespace mite::scenarios {
namespace {

// Scale source "estimate", per frame (counted by hand, besides the estimator's own counts of
// finding the two states): the camera's position from each estimated body pose (the
// quaternion's rotation matrix, 12 products; the mount's lever arm rotated, 9; the position
// added, 3 element-wise), the displacement between them (3 subtractions) and its length (3 MACs,
// a square root).
constexpr std::int64_t kEstimateScaleMacs = 2 * (12 + 9) + 3;
constexpr std::int64_t kEstimateScaleElementwiseOps = 2 * 3 + 3 + 1;
// Scale source "ground_plane", per frame (besides the estimator's counts of finding the two
// states): each frame's camera rotation from the estimated attitude (the quaternion's rotation
// matrix, 12 products; its product with the fixed mount-to-optical rotation, 27 MACs), the
// rotation between them (27), the camera's height (the mount's lever arm, 3 MACs, and the
// position added, 1 op) and the down direction (3 negations).
constexpr std::int64_t kGroundCueMacs = 2 * (12 + 27) + 27 + 3;
constexpr std::int64_t kGroundCueElementwiseOps = 1 + 3;

class VisualOdometryTask : public Task {
 public:
  explicit VisualOdometryTask(const TaskConfig& config)
      : config_(&config), settings_(&*config.visual_odometry), state_(navigate::initial_vo_state(settings_->params)) {}

  void run(TaskContext& context) override {
    const Eigen::Isometry3d world_from_optical = context.camera_pose() * Eigen::Isometry3d(render::body_from_optical());
    if (truth_.empty()) first_world_from_optical_ = world_from_optical;
    const navigate::Pose truth = first_world_from_optical_.inverse() * world_from_optical;
    // Scale from the distance the camera really moved (the classic KITTI monocular set-up), or
    // from the distance the robot's IMU says it moved, dead-reckoned from its state at the first frame.
    double scale = truth_.empty() ? 0.0 : (truth.translation() - truth_.back().translation()).norm();
    std::uint64_t inertial_samples = 0;
    sim::OpCounts estimate_ops;
    if (settings_->scale_source == ScaleSource::imu) {
      if (!inertial_) {
        const sim::BodyState body = context.body_state();
        inertial_ = navigate::InertialState{context.now(), body.pose.orientation, body.linear_velocity, body.pose.position, 0};
      }
      const Eigen::Vector3d camera =
          robots::world_from_camera(sim::Pose{inertial_->position_m, inertial_->world_from_body}, context.camera_mount())
              .translation();
      scale = truth_.empty() ? 0.0 : (camera - inertial_camera_position_).norm();
      inertial_camera_position_ = camera;
      inertial_samples = inertial_->samples - inertial_samples_charged_;
      inertial_samples_charged_ = inertial_->samples;
    } else if (settings_->scale_source == ScaleSource::estimate && !settings_->controllers_read_truth) {
      scale = truth_.empty() ? 0.0 : estimate_scale(context, estimate_ops);
    }
    std::optional<navigate::GroundPlaneCue> ground;
    if (settings_->scale_source == ScaleSource::ground_plane) {
      scale = 0.0;  // without the robot's state the floor cannot be placed: the pose is held
      ground = ground_plane_cue(context, estimate_ops);
    }
    const render::Image& frame = context.frame();
    const cv::Mat image(frame.height, frame.width, CV_8UC1, const_cast<std::uint8_t*>(frame.pixels.data()));
    const navigate::VoStepResult step =
        navigate::vo_step(state_, image.clone(), scale, settings_->params, ground ? &*ground : nullptr);
    if (step.ground_plane) {
      ++ground_fits_;
      ground_floor_points_ += static_cast<std::int64_t>(step.ground_plane->floor_points);
      ground_fits_with_floor_ += step.ground_plane->scale.has_value();
    }
    check_vo_pose(step.pose, context.robot_name(), config_->name, context.now());
    const std::size_t index = estimate_.size();
    estimate_.push_back(index == 0 ? navigate::Pose::Identity() : estimate_.back());  // until its result arrives
    pose_delivered_.push_back(false);
    produced_.push_back(step.pose);
    truth_.push_back(truth);
    times_.push_back(context.now());
    pose_updates_ += step.pose_updated;
    tracked_ += static_cast<std::int64_t>(step.tracked);
    redetections_ += step.redetected;
    work_ += step.work;

    energy::TaskWork work;
    work.compute = step.work.ops();
    work.compute.macs_fp32 += static_cast<std::int64_t>(inertial_samples * navigate::kInertialMacsPerSample);
    work.compute += estimate_ops;
    work.input_bits = static_cast<std::int64_t>(frame.pixels.size()) * 8;  // the frame goes up
    work.output_bits = 12 * 32;                                            // a 3x4 float pose comes back
    const navigate::Pose pose = step.pose;
    const bool updated = step.pose_updated;
    TaskContext* on = &context;
    context.invoke(work, [this, on, pose, updated, index](energy::Placement where, sim::Time latency, bool delivered) {
      const Eigen::Vector3d p = pose.translation();
      on->record(delivered ? "pose" : "lost",
                 {where == energy::Placement::offload ? 1.0 : 0.0, sim::to_seconds(latency), p.x(), p.y(), p.z()});
      if (!delivered) {
        ++poses_lost_;
        return;
      }
      set_delivered_pose(index, pose);
      on->deliver_pose(times_[index], world_from_body(pose, on->camera_mount()), updated);
    });
  }

  void on_imu(TaskContext&, const robots::ImuSample& sample, const Eigen::Vector3d& gravity) override {
    if (inertial_)
      navigate::propagate(*inertial_, navigate::InertialSample{sample.time, sample.specific_force_m_s2, sample.angular_rate_rad_s},
                          gravity);
  }

  // Accuracy against the camera's true motion. The KITTI relative error uses sub-sequence
  // lengths of 10 %, 20 %, ..., 80 % of the path (KITTI's 100-800 m are longer than a
  // microrobot's runs).
  nlohmann::json report(TaskOutputs& outputs) const override {
    const auto frames = static_cast<std::int64_t>(truth_.size());
    const std::string csv = "trajectory_" + outputs.robot_name() + "_" + config_->name + ".csv";
    nlohmann::json row = {{"task", config_->name},
                          {"detector", navigate::to_string(settings_->params.detector.kind)},
                          {"scale_source", to_string(settings_->scale_source)},
                          {"frames", frames},
                          {"poses_delivered", std::count(pose_delivered_.begin(), pose_delivered_.end(), true)},
                          {"poses_lost", poses_lost_},
                          {"pose_updates", pose_updates_},
                          {"redetections", redetections_},
                          {"mean_tracked", frames ? static_cast<double>(tracked_) / static_cast<double>(frames) : 0.0},
                          {"path_length_m", path_length(truth_)},
                          {"trajectory_csv", csv}};
    if (frames > 0) row["work_per_frame"] = vo_work_per_frame_json(work_, frames);
    if (settings_->scale_source == ScaleSource::ground_plane)
      row["ground_plane"] = {{"fits", ground_fits_},
                             {"fits_with_floor", ground_fits_with_floor_},
                             {"mean_floor_points", ground_fits_ ? static_cast<double>(ground_floor_points_) / static_cast<double>(ground_fits_) : 0.0}};
    add_vo_accuracy_json(row, estimate_, truth_);
    if (const auto kitti = outputs.kitti_estimate(config_->name, produced_)) {
      row["kitti_estimate"] = kitti->first;
      row["kitti_ground_truth"] = kitti->second;
    }
    std::vector<double> times;
    for (const sim::Time t : times_) times.push_back(sim::to_seconds(t));
    outputs.write_file(csv, vo_trajectory_csv(times, truth_, estimate_, &first_world_from_optical_));
    return row;
  }

 private:
  // Scale source "estimate": how far the camera moved from the previous frame to this one in the
  // robot's state estimate as it knows both now (its mission's: IMU propagation from the newest
  // correction, VO's own delivered poses among them), so a correction that arrived between the
  // frames moves both ends and does not enter the scale as a jump (fed back, such jumps grew
  // without bound). No estimate at either frame: 0 (the pose is held).
  double estimate_scale(const TaskContext& context, sim::OpCounts& ops) const {
    const estimate::StateAt then = context.estimate_at(times_.back()), now = context.estimate_at(context.now());
    ops += then.ops;
    ops += now.ops;
    if (!then.state || !now.state) return 0.0;
    const auto camera = [&](const estimate::EstimatedState& s) -> Eigen::Vector3d {
      return robots::world_from_camera(sim::Pose{s.position_m, s.world_from_body}, context.camera_mount()).translation();
    };
    ops.macs_fp32 += kEstimateScaleMacs;
    ops.elementwise_ops += kEstimateScaleElementwiseOps;
    return (camera(*now.state) - camera(*then.state)).norm();
  }

  // Scale source "ground_plane": the floor as the robot knows it at this frame, from the state its
  // controllers act on (the estimate; the truth for the oracle baseline): gravity's direction in
  // the camera's optical frame and the camera's height above the floor (the world's z = 0), or
  // the design height ground_plane/camera_height_m; and the camera's rotation since the previous
  // frame in the same states (the estimate's attitude is its gyroscope's between corrections; both
  // as known now, every correction since replayed). No estimate yet: none.
  std::optional<navigate::GroundPlaneCue> ground_plane_cue(const TaskContext& context, sim::OpCounts& ops) {
    std::optional<estimate::EstimatedState> now = true_state(context.body_state());
    std::optional<estimate::EstimatedState> then = previous_true_state_;
    previous_true_state_ = now;
    if (!settings_->controllers_read_truth) {
      const estimate::StateAt at_now = context.estimate_at(context.now());
      ops += at_now.ops;
      now = at_now.state;
      then.reset();
      if (!times_.empty()) {
        const estimate::StateAt at_then = context.estimate_at(times_.back());
        ops += at_then.ops;
        then = at_then.state;
      }
    }
    if (!now) return std::nullopt;
    const auto world_from_optical = [&](const estimate::EstimatedState& s) {
      return robots::world_from_camera(sim::Pose{s.position_m, s.world_from_body}, context.camera_mount()) *
             Eigen::Isometry3d(render::body_from_optical());
    };
    const Eigen::Isometry3d current = world_from_optical(*now);
    const Eigen::Vector3d down = -current.linear().row(2).transpose();
    navigate::GroundPlaneCue cue{cv::Vec3d(down.x(), down.y(), down.z()),
                                 settings_->camera_height_m.value_or(current.translation().z()), std::nullopt};
    if (then) {
      const Eigen::Matrix3d turn = world_from_optical(*then).linear().transpose() * current.linear();
      cv::Matx33d r;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = turn(i, j);
      cue.previous_from_current = r;
    }
    ops.macs_fp32 += kGroundCueMacs;
    ops.elementwise_ops += kGroundCueElementwiseOps;
    return cue;
  }

  // VO's pose (the camera's optical frame in the first frame's) as the body's pose in the world:
  // the first frame's camera pose is where the robot started (its known start pose and mount).
  Eigen::Isometry3d world_from_body(const navigate::Pose& pose, const robots::CameraMount& mount) const {
    const Eigen::Isometry3d world_from_optical = first_world_from_optical_ * pose;
    const Eigen::Isometry3d camera_from_optical(render::body_from_optical());
    const Eigen::Isometry3d body_from_camera = robots::world_from_camera(sim::Pose{}, mount);
    return world_from_optical * camera_from_optical.inverse() * body_from_camera.inverse();
  }

  // Frame `frame`'s pose has arrived: it is the estimate for that frame and for the frames after
  // it up to the next one whose pose had already arrived (results can overtake each other when
  // one needed retransmissions).
  void set_delivered_pose(std::size_t frame, const navigate::Pose& pose) {
    pose_delivered_[frame] = true;
    estimate_[frame] = pose;
    for (std::size_t k = frame + 1; k < estimate_.size() && !pose_delivered_[k]; ++k) estimate_[k] = pose;
  }

  const TaskConfig* config_;
  const VisualOdometryConfig* settings_;
  navigate::VoState state_;
  // Camera-to-world in the first frame's optical frame, one per frame. `estimate_` is the pose the
  // robot had received for each frame: the frame's own once its result is delivered, else the
  // last delivered one before it (the start pose before any).
  navigate::Trajectory estimate_, truth_;
  navigate::Trajectory produced_;  // each frame's pose as VO produced it, delivered or not (/outputs/kitti)
  std::vector<bool> pose_delivered_;
  std::int64_t poses_lost_ = 0;
  std::vector<sim::Time> times_;
  Eigen::Isometry3d first_world_from_optical_ = Eigen::Isometry3d::Identity();
  std::int64_t pose_updates_ = 0, tracked_ = 0, redetections_ = 0;
  navigate::VoStepWork work_;  // summed over the frames, for the report's per-frame counts
  // Scale source "imu": dead reckoning from the robot's IMU, started at the first frame.
  std::optional<navigate::InertialState> inertial_;
  Eigen::Vector3d inertial_camera_position_ = Eigen::Vector3d::Zero();  // at the previous frame
  std::uint64_t inertial_samples_charged_ = 0;
  std::optional<estimate::EstimatedState> previous_true_state_;  // "ground_plane" for the oracle baseline
  // Scale source "ground_plane": frames fitted, of them those that found the floor, and the
  // floor points summed over the fits.
  std::int64_t ground_fits_ = 0, ground_fits_with_floor_ = 0, ground_floor_points_ = 0;
};

void read_visual_odometry_task(ObjectReader& task, TaskReadContext& c, TaskConfig& config) {
  config.visual_odometry = read_visual_odometry(task, c.camera, c.files, c.problems);
}

// Scale source "estimate" reads the state the robot's mission gives its controllers.
void link_visual_odometry(TaskConfig& task, const RobotConfig& robot, const std::string& path, Problems& problems) {
  VisualOdometryConfig& vo = *task.visual_odometry;
  if (vo.scale_source != ScaleSource::estimate && vo.scale_source != ScaleSource::ground_plane) return;
  const std::string source = std::string("\"") + to_string(vo.scale_source) + "\"";
  const auto mission = std::find_if(robot.tasks.begin(), robot.tasks.end(), [](const TaskConfig& t) { return t.kind == "mission"; });
  if (mission == robot.tasks.end()) {
    problems.add(path + "/scale_source", source + " needs the robot's state estimate, which its mission task keeps, and this robot has none (use \"truth\" or \"imu\")");
    return;
  }
  const bool ground_robot = robot.kind == "rig" || robot.kind == "walker";
  if (vo.scale_source == ScaleSource::ground_plane && !ground_robot && !robot.altimeter && !vo.camera_height_m)
    problems.add(path + "/scale_source", source + " needs the camera's height above the floor: a " + robot.kind +
                                             " has it from an altimeter (/robots/*/altimeter) or from ground_plane/camera_height_m");
  if (const auto* m = std::any_cast<MissionConfig>(&mission->settings)) vo.controllers_read_truth = m->estimator.state_source == StateSource::truth;
}

}  // namespace

TaskKind task_kind_visual_odometry() {
  return {.name = "visual_odometry", .trigger = TaskTrigger::camera_frame, .report_section = "navigation",
          .needs_labels = false, .stage = Stage::visual_odometry, .read = read_visual_odometry_task,
          .make = make_task<VisualOdometryTask>, .link = link_visual_odometry, .ends_run = false};
}

}  // namespace mite::scenarios
