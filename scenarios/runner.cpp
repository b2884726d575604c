#include "scenarios/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

#include "energy/series_csv.hpp"
#include "energy/units.hpp"
#include "mite/build_info.hpp"
#include "scenarios/load.hpp"
#include "scenarios/numeric_guards.hpp"
#include "scenarios/output_dir.hpp"
#include "scenarios/output_files.hpp"
#include "autonomy/classify/datasets.hpp"
#include "autonomy/classify/frame_classifier.hpp"
#include "autonomy/classify/train_job.hpp"
#include "autonomy/navigate/inertial_odometry.hpp"
#include "autonomy/navigate/trajectory_metrics.hpp"
#include "render/camera.hpp"
#include "render/context.hpp"
#include "render/coverage_bound.hpp"
#include "render/label_stats.hpp"
#include "render/renderer.hpp"
#include "render/image.hpp"
#include "robots/camera_mount.hpp"
#include "robots/imu.hpp"
#include "scenarios/kitti_export.hpp"
#include "scenarios/vo_metrics.hpp"
#include "scenarios/placement_task.hpp"
#include "scenarios/robot_model.hpp"
#include "scenarios/scene_builder.hpp"
#include "scenarios/stage_profile.hpp"
#include "sim/event_queue.hpp"
#include "sim/trace.hpp"
#include "sim/world.hpp"

namespace mite::scenarios {
namespace {

// Priorities of events that share a time: physics first, then what reads its result.
constexpr int kPriorityPhysics = 0;
constexpr int kPriorityCamera = 3;
constexpr int kPrioritySnapshot = 4;
constexpr int kPriorityTask = 5;
constexpr int kPriorityStateSample = 10;
constexpr int kPriorityEnergySample = 11;

using nlohmann::json;

double joules(energy::Femtojoules fj) { return energy::joules_from_femtojoules(fj); }

json pose_json(const sim::BodyState& s) {
  const auto& p = s.pose.position;
  const auto& q = s.pose.orientation;
  return {{"position_m", {p.x(), p.y(), p.z()}},
          {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"linear_velocity_m_s", {s.linear_velocity.x(), s.linear_velocity.y(), s.linear_velocity.z()}}};
}

// A visual-odometry task's run state: the estimator, and both trajectories frame by frame.
struct VoRun {
  const TaskConfig* config = nullptr;
  std::size_t task = 0;  // index of its PlacementTask in RobotRun::tasks
  navigate::VoState state;
  // Camera-to-world in the first frame's optical frame, one per frame. `estimate` is the pose the
  // robot had received for each frame: the frame's own once its result is delivered, else the
  // last delivered one before it (the start pose before any); see set_delivered_pose.
  navigate::Trajectory estimate, truth;
  navigate::Trajectory produced;  // each frame's pose as VO produced it, delivered or not (/outputs/kitti)
  std::vector<bool> pose_delivered;
  std::int64_t poses_lost = 0;
  std::vector<sim::Time> times;
  Eigen::Isometry3d first_world_from_optical = Eigen::Isometry3d::Identity();
  std::int64_t pose_updates = 0, tracked = 0, detected = 0, redetections = 0;
  navigate::VoStepWork work;  // summed over the frames, for the report's per-frame counts
  // Scale source "imu": dead reckoning from the robot's IMU, started at the first frame.
  std::optional<navigate::InertialState> inertial;
  Eigen::Vector3d inertial_camera_position = Eigen::Vector3d::Zero();  // at the previous frame
  std::uint64_t inertial_samples_charged = 0;
};

// A classify task's run state: the network, and what it answered against the label pass.
struct ClassifyRun {
  const TaskConfig* config = nullptr;
  std::size_t task = 0;  // index of its PlacementTask in RobotRun::tasks
  std::shared_ptr<classify::Classifier> classifier;  // shared with every task naming the same weights
  std::vector<std::vector<std::int64_t>> confusion;  // [true label][predicted label]
  // Frames with a card big enough (each one an inference), and what became of their answers:
  // scored when delivered, counted as lost when a transfer ran out of retries.
  std::int64_t frames_with_card = 0, classified = 0, correct = 0, lost = 0;
  energy::ComputeWork work;  // summed over the inferences, as counted for the ledger
};

// One robot's run state: its model in the world, devices, energy account and tasks.
struct RobotRun {
  const RobotConfig* config = nullptr;
  std::unique_ptr<RobotModel> model;
  sim::BodyIndex body = 0;
  std::unique_ptr<energy::EnergyAccount> account;
  std::optional<robots::Imu> imu;
  std::unique_ptr<sim::RandomStream> radio_loss;
  std::map<std::string, energy::Femtojoules> work_charged;  // per actuator, to charge only what is new
  std::optional<render::CameraState> camera;
  render::Image frame;  // the latest exposure, noisy, as the robot's software sees it
  std::int64_t exposures = 0;
  std::int64_t pixels_read = 0;
  std::uint64_t last_frame_hash = 0;
  std::vector<VoRun> visual_odometry;
  std::vector<ClassifyRun> classifiers;
  render::LabelImage labels;  // the label pass of the latest exposure, when a classifier needs it
  std::vector<PlacementTask> tasks;
  std::vector<sim::ProcessId> task_processes;
  sim::EventId depletion_event;
  // energy_NAME.csv, written while the run lasts so that memory stays flat in simulated time.
  std::optional<sim::OutputFile> energy_csv;
  bool alive = true;
  robots::SharedChannel* channel = nullptr;  // the base station's shared channel, if the scenario has one

  RobotResources resources(const energy::BaseStation& base) {
    return RobotResources{account.get(), &config->prices, &config->processor, &config->link, &base, &config->radio,
                          radio_loss.get(), channel};
  }
};

// The dynamic data of one run (MuJoCo's "data"), built from the immutable config.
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
};

// The scene as `viewer`'s camera sees it now.
void compose(RunState& run, const RobotRun& viewer) {
  const auto index = static_cast<std::size_t>(&viewer - run.robots.data());
  compose_scene(*run.static_scene, *run.config, *run.world, run.robot_bodies, index, run.scene);
}

Eigen::Isometry3d camera_pose(const RunState& run, const RobotRun& robot) {
  return robots::world_from_camera(run.world->body_state(robot.body).pose, robot.config->camera->mount);
}

void sample_state(RunState& run) {
  for (const RobotRun& robot : run.robots) {
    const auto s = run.world->body_state(robot.body);
    const double values[] = {s.pose.position.x(), s.pose.position.y(), s.pose.position.z(),
                             s.pose.orientation.w(), s.pose.orientation.x(), s.pose.orientation.y(),
                             s.pose.orientation.z(), s.linear_velocity.x(), s.linear_velocity.y(),
                             s.linear_velocity.z(), s.angular_velocity.x(), s.angular_velocity.y(),
                             s.angular_velocity.z()};
    run.trace.record(run.scheduler.now(), robot.config->name, "state", values);
  }
  run.world->hash_state(run.trace.state());
}

// The battery's depletion is an event at the exact nanosecond the current draws empty it;
// every charge or draw change moves that instant, so it is predicted again after each.
void reschedule_depletion(RunState& run, RobotRun& robot) {
  run.scheduler.cancel(robot.depletion_event);
  robot.depletion_event = {};
  if (!robot.alive) return;
  const auto at = robot.account->depletion_time();
  if (!at) return;
  const sim::Time when = std::max(*at, run.scheduler.now());
  robot.depletion_event = run.scheduler.schedule_at(when, [&robot, when] { robot.account->advance(when); }, kPriorityPhysics);
}

void on_depleted(RunState& run, RobotRun& robot, sim::Time at) {
  robot.alive = false;
  robot.model->disable();
  run.trace.record(at, robot.config->name, "depleted", {sim::to_seconds(at)});
  for (auto id : robot.task_processes) run.scheduler.stop_process(id);
  for (auto& task : robot.tasks) task.cancel_pending(run.scheduler);
}

void start_tasks(RunState& run, RobotRun& robot) {
  const auto& configs = robot.config->tasks;
  robot.tasks.reserve(configs.size());
  for (const auto& t : configs) robot.tasks.emplace_back(t.name, t.policy, t.adaptive);
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const TaskConfig* task_config = &configs[i];
    PlacementTask* task = &robot.tasks[i];
    if (task_config->visual_odometry) {  // runs on every camera frame, not on a period
      VoRun vo;
      vo.config = task_config;
      vo.task = i;
      vo.state = navigate::initial_vo_state(task_config->visual_odometry->params);
      robot.visual_odometry.push_back(std::move(vo));
      continue;
    }
    if (task_config->classify) {  // runs on camera frames that show a card
      ClassifyRun c;
      c.config = task_config;
      c.task = i;
      c.classifier = task_config->classify->classifier;
      if (!c.classifier) throw std::logic_error("run_scenario: a classify task's weights were not loaded with the scenario");
      const auto classes = static_cast<std::size_t>(c.classifier->spec.classes);
      c.confusion.assign(classes, std::vector<std::int64_t>(classes, 0));
      robot.classifiers.push_back(std::move(c));
      continue;
    }
    const std::string source = robot.config->name + "/" + task_config->name;
    robot.task_processes.push_back(run.scheduler.every(task_config->period, task_config->phase, [&run, &robot, task_config, task, source] {
      if (!robot.alive) return;
      const sim::Time started = run.scheduler.now();
      const auto placement = task->invoke(
          run.scheduler, task_config->work, robot.resources(run.config->base_station),
          [&run, &robot] { reschedule_depletion(run, robot); },
          [&run, source, started](energy::Placement where, sim::Time latency, bool delivered) {
            run.trace.record(run.scheduler.now(), source, delivered ? "result" : "lost",
                             {where == energy::Placement::offload ? 1.0 : 0.0, sim::to_seconds(latency), sim::to_seconds(started)});
          });
      run.trace.record(started, source, "invoke", {placement == energy::Placement::offload ? 1.0 : 0.0});
    }, kPriorityTask));
  }
}

// Books the mechanical work each actuator did since the last call, in whole femtojoules of
// the cumulative work, so per-step rounding never accumulates.
void charge_actuation(RunState& run, RobotRun& robot) {
  bool charged = false;
  for (const auto& w : robot.model->actuator_work()) {
    const energy::Femtojoules total = energy::femtojoules_from_joules(w.work_j);
    energy::Femtojoules& done = robot.work_charged[w.component];
    if (total <= done) continue;
    robot.account->charge(run.scheduler.now(),
                          energy::Usage{energy::Category::actuation, w.component, energy::Unit::mechanical_femtojoule, total - done},
                          robot.config->prices);
    done = total;
    charged = true;
  }
  if (charged) reschedule_depletion(run, robot);
}

void observe_imu(RunState& run, RobotRun& robot) {
  if (!robot.imu) return;
  const auto sample = robot.imu->observe(run.scheduler.now(), run.world->body_state(robot.body), run.config->physics.gravity);
  if (!sample) return;
  const auto& f = sample->specific_force_m_s2;
  const auto& w = sample->angular_rate_rad_s;
  run.trace.record(sample->time, robot.config->name, "imu", {f.x(), f.y(), f.z(), w.x(), w.y(), w.z()});
  for (auto& vo : robot.visual_odometry)
    if (vo.inertial) navigate::propagate(*vo.inertial, navigate::InertialSample{sample->time, f, w}, run.config->physics.gravity);
}

void reschedule_depletion(RunState& run, RobotRun& robot);

// Frame `frame`'s pose has arrived: it is the estimate for that frame and for the frames after
// it up to the next one whose pose had already arrived (results can overtake each other when
// one needed retransmissions).
void set_delivered_pose(VoRun& vo, std::size_t frame, const navigate::Pose& pose) {
  vo.pose_delivered[frame] = true;
  vo.estimate[frame] = pose;
  for (std::size_t k = frame + 1; k < vo.estimate.size() && !vo.pose_delivered[k]; ++k) vo.estimate[k] = pose;
}

void run_visual_odometry_step(RunState& run, RobotRun& robot, VoRun& vo, const Eigen::Isometry3d& world_from_camera) {
  const Eigen::Isometry3d world_from_optical = world_from_camera * Eigen::Isometry3d(render::body_from_optical());
  if (vo.truth.empty()) vo.first_world_from_optical = world_from_optical;
  const navigate::Pose truth = vo.first_world_from_optical.inverse() * world_from_optical;
  // Scale from the distance the camera really moved (the classic KITTI monocular set-up), or
  // from the distance the robot's IMU says it moved, dead-reckoned from its state at the first frame.
  double scale = vo.truth.empty() ? 0.0 : (truth.translation() - vo.truth.back().translation()).norm();
  std::uint64_t inertial_samples = 0;
  if (vo.config->visual_odometry->scale_source == ScaleSource::imu) {
    if (!vo.inertial) {
      const sim::BodyState body = run.world->body_state(robot.body);
      vo.inertial = navigate::InertialState{run.scheduler.now(), body.pose.orientation, body.linear_velocity, body.pose.position, 0};
    }
    const Eigen::Vector3d camera =
        robots::world_from_camera(sim::Pose{vo.inertial->position_m, vo.inertial->world_from_body}, robot.config->camera->mount)
            .translation();
    scale = vo.truth.empty() ? 0.0 : (camera - vo.inertial_camera_position).norm();
    vo.inertial_camera_position = camera;
    inertial_samples = vo.inertial->samples - vo.inertial_samples_charged;
    vo.inertial_samples_charged = vo.inertial->samples;
  }
  const cv::Mat image(robot.frame.height, robot.frame.width, CV_8UC1, robot.frame.pixels.data());
  const navigate::VoStepResult step = navigate::vo_step(vo.state, image.clone(), scale, vo.config->visual_odometry->params);
  check_vo_pose(step.pose, robot.config->name, vo.config->name, run.scheduler.now());
  const std::size_t frame = vo.estimate.size();
  vo.estimate.push_back(frame == 0 ? navigate::Pose::Identity() : vo.estimate.back());  // until its result arrives
  vo.pose_delivered.push_back(false);
  vo.produced.push_back(step.pose);
  vo.truth.push_back(truth);
  vo.times.push_back(run.scheduler.now());
  vo.pose_updates += step.pose_updated;
  vo.tracked += static_cast<std::int64_t>(step.tracked);
  vo.detected += static_cast<std::int64_t>(step.detected);
  vo.redetections += step.redetected;
  vo.work += step.work;

  energy::TaskWork work;
  work.compute = vo_compute_work(step.work);
  work.compute.macs_fp32 += static_cast<std::int64_t>(inertial_samples * navigate::kInertialMacsPerSample);
  work.input_bits = static_cast<std::int64_t>(robot.frame.pixels.size()) * 8;  // the frame goes up
  work.output_bits = 12 * 32;                                                    // a 3x4 float pose comes back
  const std::string source = robot.config->name + "/" + vo.config->name;
  const navigate::Pose pose = step.pose;
  VoRun* task = &vo;
  robot.tasks[vo.task].invoke(
      run.scheduler, work, robot.resources(run.config->base_station), [&run, &robot] { reschedule_depletion(run, robot); },
      [&run, source, pose, task, frame](energy::Placement where, sim::Time latency, bool delivered) {
        const Eigen::Vector3d p = pose.translation();
        run.trace.record(run.scheduler.now(), source, delivered ? "pose" : "lost",
                         {where == energy::Placement::offload ? 1.0 : 0.0, sim::to_seconds(latency), p.x(), p.y(), p.z()});
        if (delivered) set_delivered_pose(*task, frame, pose);
        else ++task->poses_lost;
      });
}

energy::ComputeWork classifier_work(const classify::FrameClassification& c) {
  energy::ComputeWork w;
  const auto precision = [&](const char* name) {
    const auto it = c.network->macs_by_precision.find(name);
    return it == c.network->macs_by_precision.end() ? std::int64_t{0} : it->second;
  };
  w.macs_fp32 = precision("f32");
  w.macs_int8 = precision("int8");
  w.elementwise_ops = c.network->elementwise_total + c.resample_adds;
  return w;
}

// A classification in the robot's hands, scored against the label pass.
void score_answer(ClassifyRun& task, std::int64_t label, int truth) {
  ++task.classified;
  const auto classes = static_cast<std::int64_t>(task.confusion.size());
  if (truth >= 0 && truth < classes && label >= 0 && label < classes)
    ++task.confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(label)];
  task.correct += label == truth;
}

// When a card fills enough of the view, classify the crop around it; the label pass says which
// card it is, so the answer is scored against the truth when it is delivered.
void run_classify_step(RunState& run, RobotRun& robot, ClassifyRun& task) {
  const auto seen = render::object_coverage(robot.labels);
  const render::ObjectCoverage* card = nullptr;
  for (const auto& o : seen)
    if (o.class_id > 0) {
      card = &o;
      break;
    }
  if (!card || static_cast<std::int64_t>(card->pixels) < task.config->classify->min_pixels) return;
  int x0 = robot.labels.width, y0 = robot.labels.height, x1 = -1, y1 = -1;
  for (int y = 0; y < robot.labels.height; ++y)
    for (int x = 0; x < robot.labels.width; ++x)
      if (robot.labels.object_id[static_cast<std::size_t>(y) * robot.labels.width + x] == card->object_id) {
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
  const classify::FrameView view{robot.frame.pixels, robot.frame.width, robot.frame.height, robot.frame.channels};
  const classify::FrameCrop crop{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
  const classify::FrameClassification answer = classify::classify_frame(*task.classifier, view, crop);
  check_classifier_output(answer, robot.config->name, task.config->name, run.scheduler.now());
  const int truth = static_cast<int>(card->class_id) - 1;
  ++task.frames_with_card;

  energy::TaskWork work;
  work.compute = classifier_work(answer);
  task.work += work.compute;
  work.input_bits = static_cast<std::int64_t>(crop.width) * crop.height * 8;  // the crop goes up
  work.output_bits = 8;                                                        // a label comes back
  const std::string source = robot.config->name + "/" + task.config->name;
  const std::int64_t label = answer.label;
  ClassifyRun* scored = &task;
  robot.tasks[task.task].invoke(
      run.scheduler, work, robot.resources(run.config->base_station), [&run, &robot] { reschedule_depletion(run, robot); },
      [&run, source, label, truth, scored](energy::Placement where, sim::Time latency, bool delivered) {
        run.trace.record(run.scheduler.now(), source, delivered ? "class" : "lost",
                         {where == energy::Placement::offload ? 1.0 : 0.0, sim::to_seconds(latency), static_cast<double>(label),
                          static_cast<double>(truth)});
        if (delivered) score_answer(*scored, label, truth);
        else ++scored->lost;
      });
}

// Whether any card (a primitive with a class) can cover the fewest pixels a classifier needs:
// when none can, the label pass and the classifiers would find nothing, so both are skipped.
// An upper bound, never an estimate, so the run is the same as if the pass had been made.
bool some_card_can_trigger(const render::Scene& scene, const render::CameraParams& camera, const Eigen::Isometry3d& pose,
                           const std::vector<ClassifyRun>& classifiers) {
  std::int64_t fewest = std::numeric_limits<std::int64_t>::max();
  for (const auto& task : classifiers) fewest = std::min(fewest, task.config->classify->min_pixels);
  for (const auto& p : scene.primitives)
    if (p.class_id > 0 && static_cast<std::int64_t>(render::max_pixels_covered(p, camera, pose)) >= fewest) return true;
  return false;
}

// One exposure: render what the camera sees now, add its noise, pay for the pixels read.
void expose_camera(RunState& run, RobotRun& robot) {
  if (!robot.alive) return;
  compose(run, robot);
  const auto& setup = *robot.config->camera;
  const render::Exposure e = [&] {
    const StageTimer timer(run.profile, Stage::camera);
    return render::expose(run.scene, setup.config, *robot.camera, camera_pose(run, robot), robot.frame);
  }();
  robot.pixels_read += static_cast<std::int64_t>(e.counts.pixels_read);
  robot.last_frame_hash = e.frame_hash;
  run.trace.record(run.scheduler.now(), robot.config->name, "frame",
                   {static_cast<double>(robot.exposures), robot.camera->noise.walk.sigma});
  run.trace.state().add_u64(e.frame_hash);
  if (robot.exposures < run.config->outputs.frames && !run.frames_dir.empty()) {
    char name[64];
    std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(robot.exposures));
    render::write_png(std::filesystem::path(run.frames_dir) / robot.config->name / name, robot.frame);
  }
  if (run.kitti)
    run.kitti->add_frame(static_cast<std::size_t>(&robot - run.robots.data()), run.scheduler.now(), robot.frame, camera_pose(run, robot));
  ++robot.exposures;
  robot.account->charge(run.scheduler.now(), energy::pixel_read_usage("camera", static_cast<std::int64_t>(e.counts.pixels_read)),
                        robot.config->prices);
  reschedule_depletion(run, robot);
  if (!robot.alive) return;
  const Eigen::Isometry3d pose = camera_pose(run, robot);
  for (auto& vo : robot.visual_odometry) {
    const StageTimer timer(run.profile, Stage::visual_odometry);
    run_visual_odometry_step(run, robot, vo, pose);
  }
  if (robot.classifiers.empty()) return;
  {
    const StageTimer timer(run.profile, Stage::label_pass);
    if (!some_card_can_trigger(run.scene, setup.config.camera, pose, robot.classifiers)) return;
    render::render_labels(run.scene, setup.config.camera, pose, /*with_depth=*/false, robot.labels);
  }
  for (auto& task : robot.classifiers) {
    const StageTimer timer(run.profile, Stage::classifier);
    run_classify_step(run, robot, task);
  }
}

void start_robot(RunState& run, RobotRun& robot, const RobotConfig& config) {
  robot.config = &config;
  robot.model = make_robot_model(*run.world, config);
  robot.body = robot.model->body();
  robot.account = config.battery ? std::make_unique<energy::EnergyAccount>(*config.battery)
                                 : std::make_unique<energy::EnergyAccount>();
  robot.account->on_depleted([&run, &robot](sim::Time at) { on_depleted(run, robot, at); });
  robot.radio_loss = std::make_unique<sim::RandomStream>(run.config->seed, "robot/" + config.name + "/radio/loss");
  if (config.imu) {
    robot.imu.emplace(config.imu->params, sim::RandomStream(run.config->seed, "robot/" + config.name + "/imu"));
    if (config.imu->power_w > 0.0) robot.account->set_draw(0, energy::Category::sensing, "imu", config.imu->power_w);
  }
  if (config.camera) robot.camera.emplace(render::start_camera(config.camera->config, run.config->seed, "robot/" + config.name + "/camera"));
  if (config.prices.idle_power_w > 0.0) robot.account->set_draw(0, energy::Category::idle, "base", config.prices.idle_power_w);
  if (config.prices.actuator_static_power_w > 0.0)
    for (const auto& w : robot.model->actuator_work())
      robot.account->set_draw(0, energy::Category::actuation, w.component, config.prices.actuator_static_power_w);
  reschedule_depletion(run, robot);
}

json energy_json(const energy::EnergyAccount& account) {
  const auto& ledger = account.ledger();
  json by_category = json::object();
  for (auto c : energy::kAllCategories) by_category[std::string(energy::category_name(c))] = joules(ledger.category_total(c));
  json components = json::array();
  for (const auto& e : ledger.entries())
    components.push_back({{"category", energy::category_name(e.category)},
                          {"component", e.component},
                          {"count", e.count},
                          {"unit", energy::unit_name(e.unit)},
                          {"joules", joules(e.energy)},
                          {"femtojoules", e.energy}});
  return {{"total_j", joules(ledger.total())}, {"total_fj", ledger.total()}, {"by_category", by_category}, {"components", components}};
}

json battery_json(const energy::EnergyAccount& account) {
  if (!account.has_battery()) return nullptr;
  json depleted = nullptr;
  if (account.depleted_at()) depleted = sim::to_seconds(*account.depleted_at());
  return {{"capacity_j", joules(account.capacity())}, {"remaining_j", joules(account.remaining())}, {"depleted_at_s", depleted}};
}

json tasks_json(const RobotRun& robot) {
  json tasks = json::array();
  for (const auto& t : robot.tasks) {
    const auto& tally = t.tally();
    tasks.push_back({{"name", t.component()},
                     {"placement", energy::policy_name(t.policy())},
                     {"invocations", tally.invocations},
                     {"offloaded", tally.offloaded},
                     {"delivered", tally.delivered},
                     {"lost", tally.lost},
                     {"energy_j", {{"actual", joules(tally.paid)}, {"onboard", joules(tally.onboard)}, {"offload", joules(tally.offload)}}},
                     {"actual_fj", tally.paid},
                     {"base_station_energy_j", joules(tally.base_station)},
                     {"latency_s", {{"mean", energy::mean_latency_s(tally)}, {"max", sim::to_seconds(tally.latency_max)}}},
                     {"queue_wait_s", {{"mean", energy::mean_queue_wait_s(tally)}, {"max", sim::to_seconds(tally.queue_wait_max)}}}});
  }
  return tasks;
}

// The shared channel over the run, or null for private links.
json channel_json(const std::optional<robots::SharedChannel>& channel, sim::Time end) {
  if (!channel) return nullptr;
  return {{"shared", true},
          {"transfers", channel->transfers()},
          {"busy_s", sim::to_seconds(channel->busy_until(end))},
          {"utilisation", channel->utilisation(end)},
          {"queue_wait_s", {{"mean", channel->mean_wait_s()}, {"max", sim::to_seconds(channel->wait_max())}}}};
}

std::string trajectory_csv(const VoRun& vo) {
  std::vector<double> times;
  for (const sim::Time t : vo.times) times.push_back(sim::to_seconds(t));
  return vo_trajectory_csv(times, vo.truth, vo.estimate, &vo.first_world_from_optical);
}

// Accuracy of each visual-odometry task against the camera's true motion. The KITTI relative
// error uses sub-sequence lengths of 10 %, 20 %, ..., 80 % of the path (KITTI's 100-800 m are
// longer than a microrobot's runs).
json navigation_json(const RobotRun& robot) {
  json out = json::array();
  for (const VoRun& vo : robot.visual_odometry) {
    const auto frames = static_cast<std::int64_t>(vo.truth.size());
    const double length = path_length(vo.truth);
    json row = {{"task", vo.config->name},
                {"detector", navigate::to_string(vo.config->visual_odometry->params.detector.kind)},
                {"scale_source", vo.config->visual_odometry->scale_source == ScaleSource::imu ? "imu" : "truth"},
                {"frames", frames},
                {"poses_delivered", std::count(vo.pose_delivered.begin(), vo.pose_delivered.end(), true)},
                {"poses_lost", vo.poses_lost},
                {"pose_updates", vo.pose_updates},
                {"redetections", vo.redetections},
                {"mean_tracked", frames ? static_cast<double>(vo.tracked) / static_cast<double>(frames) : 0.0},
                {"path_length_m", length},
                {"trajectory_csv", "trajectory_" + robot.config->name + "_" + vo.config->name + ".csv"}};
    if (frames > 0) row["work_per_frame"] = vo_work_per_frame_json(vo.work, frames);
    add_vo_accuracy_json(row, vo.estimate, vo.truth);
    out.push_back(row);
  }
  return out;
}

json classification_json(const RobotRun& robot) {
  json out = json::array();
  for (const ClassifyRun& c : robot.classifiers) {
    const double accuracy = c.classified ? static_cast<double>(c.correct) / static_cast<double>(c.classified) : 0.0;
    const auto per_inference = [&c](std::int64_t v) {
      return c.frames_with_card ? static_cast<double>(v) / static_cast<double>(c.frames_with_card) : 0.0;
    };
    // The confusion matrix's rows and columns by name, from the dataset the weights were trained on.
    const nlohmann::json& metadata = c.classifier->metadata;
    const std::string dataset = metadata.contains("mite.dataset") && metadata["mite.dataset"].is_string()
                                    ? metadata["mite.dataset"].get<std::string>() : "";
    out.push_back({{"task", c.config->name},
                   {"weights", c.config->classify->weights_path},
                   {"classes", classify::dataset_class_names(dataset)},
                   {"frames_with_card", c.frames_with_card},
                   {"frames_classified", c.classified},
                   {"frames_lost", c.lost},
                   {"correct", c.correct},
                   {"accuracy", accuracy},
                   {"confusion", c.confusion},
                   {"macs_per_inference", per_inference(c.work.total_macs())},
                   {"elementwise_ops_per_inference", per_inference(c.work.elementwise_ops)}});
  }
  return out;
}

json camera_json(const RobotRun& robot) {
  if (!robot.config->camera) return nullptr;
  const auto& in = robot.config->camera->config.camera.intrinsics;
  return {{"width", in.width}, {"height", in.height}, {"frames", robot.exposures}, {"pixels_read", robot.pixels_read},
          {"last_frame_hash", sim::hex64(robot.last_frame_hash)}};
}

// The JSON pointer of the first number in `value` that is NaN or infinite, if any: a run whose
// results are not finite failed, and must not leave a report that looks like a result.
std::optional<std::string> first_non_finite(const json& value, const std::string& path) {
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (!std::isfinite(v)) return path.empty() ? std::string("/") : path;
  } else if (value.is_object()) {
    for (const auto& [key, child] : value.items())
      if (auto p = first_non_finite(child, path + "/" + key)) return p;
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      if (auto p = first_non_finite(value[i], path + "/" + std::to_string(i))) return p;
  }
  return std::nullopt;
}

// `mite render`: physics (and everything else) runs up to the requested time, then one frame
// of the chosen camera is rendered, with and without noise, and the run ends.
RunResult take_snapshot(RunState& run, const SnapshotRequest& request) {
  namespace fs = std::filesystem;
  RobotRun* robot = nullptr;
  for (auto& r : run.robots)
    if (r.config->camera && (request.robot.empty() || r.config->name == request.robot)) {
      robot = &r;
      break;
    }
  if (!robot)
    throw InputError({request.robot.empty() ? std::string("the scenario has no robot with a camera (/robots/*/camera)")
                                            : "robot \"" + request.robot + "\" has no camera or does not exist"});
  std::string failure;
  run.scheduler.every(run.config->physics.dt, run.config->physics.dt, [&] {
    const sim::Time step_start = run.world->time();
    for (auto& r : run.robots) r.model->apply_controls(step_start);
    try {
      run.world->step();
    } catch (const sim::PhysicsDivergence& e) {
      failure = e.what();
      run.scheduler.stop();
      return;
    }
    for (auto& r : run.robots) r.model->after_step();
  }, kPriorityPhysics);
  RunResult result;
  run.scheduler.schedule_at(request.at, [&] {
    compose(run, *robot);
    render::Image noisy, clean;
    render::expose(run.scene, robot->config->camera->config, *robot->camera, camera_pose(run, *robot), noisy, &clean);
    const fs::path png(request.png_path);
    const fs::path clean_png = png.parent_path() / (png.stem().string() + "-clean" + png.extension().string());
    for (const auto& [path, image] : {std::pair{png, &noisy}, std::pair{clean_png, &clean}}) {
      render::write_png(path, *image);  // whole, never through a link (sim/output_file.hpp)
      result.snapshot_files.push_back(path.string());
    }
    run.scheduler.stop();
  }, kPrioritySnapshot);
  run.scheduler.run_until(request.at);
  if (!failure.empty()) throw SimulationFailure(failure);
  return result;
}

}  // namespace

RunResult run_scenario(const ScenarioConfig& config, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  namespace fs = std::filesystem;

  RunState run;
  run.config = &config;
  StageProfile profile;
  if (options.profile) run.profile = &profile;
  std::optional<StageTimer> setup_timer(std::in_place, run.profile, Stage::setup);
  run.world = std::make_unique<sim::World>(config.physics);
  for (const auto& o : config.obstacles) run.world->add_obstacle(o);
  run.robots.resize(config.robots.size());
  for (std::size_t i = 0; i < config.robots.size(); ++i) start_robot(run, run.robots[i], config.robots[i]);
  for (const auto& robot : run.robots) run.robot_bodies.push_back(robot.body);
  if (config.shared_channel) {
    run.channel.emplace();
    for (auto& robot : run.robots) robot.channel = &*run.channel;
  }
  bool any_camera = false;
  for (const auto& r : config.robots) any_camera = any_camera || r.camera.has_value();
  if (any_camera || options.snapshot) run.static_scene = build_static_scene(config);

  if (options.snapshot) return take_snapshot(run, *options.snapshot);

  // Every output goes into a staging folder, swapped into the output folder only when the run
  // succeeded (scenarios/output_dir.hpp); on any failure or interruption `out` removes it.
  StagedOutputDir out(options.out_dir);
  if (config.outputs.frames > 0 && any_camera) {
    run.frames_dir = out.staged("frames");
    for (const auto& r : config.robots)
      if (r.camera) fs::create_directories(fs::path(run.frames_dir) / r.name);
  }
  if (config.outputs.kitti && any_camera) {
    run.kitti.emplace(out.staging());
    for (std::size_t i = 0; i < config.robots.size(); ++i)
      if (config.robots[i].camera) run.kitti->add_camera(i, config.robots[i].name, config.robots[i].camera->config.camera.intrinsics);
  }
  RunResult result;
  result.report_path = (fs::path(options.out_dir) / "report.json").string();
  if (options.write_trace) {
    result.trace_path = (fs::path(options.out_dir) / "trace.jsonl").string();
    run.trace.write_jsonl(out.staged("trace.jsonl"));
  }
  for (auto& robot : run.robots) {
    robot.energy_csv.emplace(out.staged("energy_" + robot.config->name + ".csv"), std::size_t{16} << 10);
    robot.energy_csv->write(energy::energy_csv_header());
  }

  std::string failure;
  bool interrupted = false;
  std::int64_t steps = 0;
  run.scheduler.every(config.physics.dt, config.physics.dt, [&] {
    if (options.interrupt && options.interrupt->load(std::memory_order_relaxed)) {
      interrupted = true;
      run.scheduler.stop();
      return;
    }
    if (options.on_progress && ++steps % 32 == 0) options.on_progress(run.scheduler.now(), config.duration);
    const StageTimer timer(run.profile, Stage::physics);
    const sim::Time step_start = run.world->time();
    for (auto& robot : run.robots)
      if (robot.alive) robot.model->apply_controls(step_start);
    try {
      run.world->step();
    } catch (const sim::PhysicsDivergence& e) {
      failure = e.what();
      run.scheduler.stop();
      return;
    }
    for (auto& robot : run.robots) {
      if (!robot.alive) continue;
      robot.model->after_step();
      charge_actuation(run, robot);
      observe_imu(run, robot);
    }
  }, kPriorityPhysics);
  run.scheduler.every(config.outputs.state_interval, 0, [&] { sample_state(run); }, kPriorityStateSample);
  run.scheduler.every(config.outputs.energy_interval, 0, [&] {
    for (auto& robot : run.robots) robot.energy_csv->write(energy::energy_csv_row(robot.account->sample(run.scheduler.now())));
  }, kPriorityEnergySample);
  for (auto& robot : run.robots) {
    start_tasks(run, robot);
    if (robot.config->camera) {
      RobotRun* r = &robot;
      robot.task_processes.push_back(run.scheduler.every(robot.config->camera->period, robot.config->camera->phase,
                                                         [&run, r] { expose_camera(run, *r); }, kPriorityCamera));
    }
  }

  // A guard inside an event (a non-finite VO pose or network output) throws SimulationFailure; a
  // robot model or the energy books meeting a non-finite value throw sim::NumericDivergence, and
  // a total beyond what int64 can hold std::overflow_error. Either way the run stops there and
  // fails like physics divergence.
  setup_timer.reset();
  try {
    run.scheduler.run_until(config.duration);
  } catch (const SimulationFailure& e) {
    failure = e.what();
  } catch (const sim::PhysicsDivergence& e) {  // from a robot model's own step: names body and time
    failure = e.what();
  } catch (const sim::NumericDivergence& e) {
    failure = "at t = " + sim::format_time(run.scheduler.now()) + ": " + e.what();
  } catch (const std::overflow_error& e) {
    failure = "at t = " + sim::format_time(run.scheduler.now()) + ": " + e.what();
  }
  if (interrupted) throw Interrupted("interrupted at t = " + std::to_string(sim::to_seconds(run.scheduler.now())) + " s; nothing written");
  if (!failure.empty()) throw SimulationFailure(failure);
  const sim::Time end = run.scheduler.now();
  for (auto& robot : run.robots) {
    robot.account->advance(end);
    const auto& ledger = robot.account->ledger();
    std::vector<double> totals;
    for (auto c : energy::kAllCategories) totals.push_back(joules(ledger.category_total(c)));
    run.trace.record(end, robot.config->name, "energy", totals);
  }

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  json robots = json::array();
  double base_station_j = 0.0;
  energy::Femtojoules base_station_fj = 0;
  for (std::size_t i = 0; i < run.robots.size(); ++i) {
    const RobotRun& robot = run.robots[i];
    for (const auto& t : robot.tasks) base_station_fj = energy::checked_add(base_station_fj, t.tally().base_station);
    json navigation = navigation_json(robot);
    // /outputs/kitti: each VO task's estimate beside the true poses, for the KITTI devkit and evo.
    for (std::size_t v = 0; run.kitti && v < robot.visual_odometry.size(); ++v) {
      const VoRun& vo = robot.visual_odometry[v];
      navigation[v]["kitti_estimate"] = run.kitti->add_estimate(i, vo.config->name, vo.produced);
      navigation[v]["kitti_ground_truth"] = (fs::path("kitti") / robot.config->name / "poses" / "00.txt").string();
    }
    robots.push_back({{"id", i},
                      {"name", robot.config->name},
                      {"kind", robot.config->kind},
                      {"final", pose_json(run.world->body_state(robot.body))},
                      {"energy", energy_json(*robot.account)},
                      {"battery", battery_json(*robot.account)},
                      {"tasks", tasks_json(robot)},
                      {"camera", camera_json(robot)},
                      {"navigation", navigation},
                      {"classification", classification_json(robot)},
                      {"energy_csv", "energy_" + robot.config->name + ".csv"}});
  }
  base_station_j = joules(base_station_fj);
  json renderer = nullptr;
  if (run.static_scene) {
    const auto& driver = render::driver_info();
    renderer = {{"vendor", driver.vendor}, {"renderer", driver.renderer}, {"version", driver.version}, {"environment", driver.environment}};
  }
  const double sim_s = sim::to_seconds(end);
  // Every file the scenario named and the loader read: its key, resolved path and sha256.
  json inputs = json::array();
  for (const InputFileRecord& f : config.input_files) inputs.push_back({{"key", f.key}, {"path", f.path}, {"sha256", f.sha256}});
  result.report = {
      {"schema", "mite.report/1"},
      {"mite_version", build_info::version},
      {"build", {{"type", build_info::build_type}, {"compiler", build_info::compiler}}},
      {"scenario", {{"name", config.name}, {"sha256", config.sha256}, {"source", config.source}, {"inputs", inputs}}},
      {"seed", config.seed},
      {"sim_time_s", sim_s},
      {"wall_time_s", wall_s},
      {"realtime_factor", wall_s > 0 ? sim_s / wall_s : 0.0},
      {"events", run.scheduler.executed()},
      {"trace_records", run.trace.records()},
      {"trace_hash", sim::hex64(run.trace.hash())},
      {"robots", robots},
      {"base_station", {{"energy_j", base_station_j}, {"channel", channel_json(run.channel, end)}}},
      {"renderer", renderer},
  };
  if (run.profile) result.report["profile"] = profile_json(profile, wall_s);
  if (auto where = first_non_finite(result.report, ""))
    throw SimulationFailure("a result is not a finite number (report.json " + *where +
                            "): a diverged estimate or network output; no report written");
  for (const RobotRun& robot : run.robots)
    for (const VoRun& vo : robot.visual_odometry)
      write_file_atomic(out.staged("trajectory_" + robot.config->name + "_" + vo.config->name + ".csv"), trajectory_csv(vo));
  for (RobotRun& robot : run.robots) robot.energy_csv->flush();
  run.trace.close();
  if (run.kitti) run.kitti->finish();
  write_file_atomic(out.staged("report.json"), result.report.dump(2) + "\n");
  if (options.before_commit) options.before_commit(out.staging());
  // A signal that came after the last event still means: nothing written.
  if (options.interrupt && options.interrupt->load())
    throw Interrupted("interrupted at t = " + std::to_string(sim::to_seconds(end)) + " s, while writing the outputs; nothing written");
  out.commit();
  return result;
}

}  // namespace mite::scenarios
