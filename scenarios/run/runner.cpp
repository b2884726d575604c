#include "scenarios/run/runner.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "energy/series_csv.hpp"
#include "energy/units.hpp"
#include "render/renderer.hpp"
#include "robots/camera_mount.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/report/report_json.hpp"
#include "scenarios/run/frame_outputs.hpp"
#include "scenarios/run/output_dir.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/run/run_outputs.hpp"
#include "scenarios/run/priorities.hpp"
#include "scenarios/run/snapshot.hpp"
#include "scenarios/run/world_steps.hpp"
#include "scenarios/run/run_state.hpp"

namespace mite::scenarios {
namespace {

double joules(energy::Femtojoules fj) { return energy::joules_from_femtojoules(fj); }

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

void on_depleted(RunState& run, RobotRun& robot, sim::Time at) {
  robot.alive = false;
  robot.model->disable();
  run.trace.record(at, robot.config->name, "depleted", {sim::to_seconds(at)});
  for (auto id : robot.task_processes) run.scheduler.stop_process(id);
  for (auto& task : robot.tasks) task.cancel_pending(run.scheduler);
  robot.share.cancel_pending(run.scheduler);
  for (auto& slot : robot.task_slots) slot.host->done();  // a mission ends at depletion
}

// Every task gets its kind's run state and its view of the run; periodic ones get a process,
// frame ones run from expose_camera.
void start_tasks(RunState& run, RobotRun& robot) {
  const auto& configs = robot.config->tasks;
  robot.tasks.reserve(configs.size());
  for (const auto& t : configs) robot.tasks.emplace_back(t.name, t.policy, t.adaptive);
  robot.task_slots.reserve(configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const TaskKind& kind = task_kind(configs[i].kind);
    robot.task_slots.push_back(TaskSlot{&kind, kind.make(configs[i]), std::make_unique<TaskHost>(run, robot, i)});
    run.tasks_to_finish += kind.ends_run;
  }
  for (std::size_t i = 0; i < configs.size(); ++i) {
    TaskSlot* slot = &robot.task_slots[i];
    if (slot->kind->trigger != TaskTrigger::period) continue;
    robot.task_processes.push_back(run.scheduler.every(configs[i].period, configs[i].phase, [&run, &robot, slot] {
      if (!robot.alive) return;
      std::optional<StageTimer> timer;
      if (slot->kind->stage) timer.emplace(run.profile, *slot->kind->stage);
      slot->task->run(*slot->host);
      if (run.task_observer) run.task_observer(robot, *slot);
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
                          energy::Usage{energy::Category::actuation, w.component, energy::Unit::mechanical_femtojoule, total - done});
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
  for (auto& slot : robot.task_slots) slot.task->on_imu(*slot.host, *sample, run.config->physics.gravity);
  if (run.imu_observer) run.imu_observer(robot, *sample);
}

// A downward range reading when one is due: the ray from the body's origin along its -z axis to
// the first static surface, the reading's noise and limits (robots/altimeter.hpp), charged per
// reading (sensing/altimeter), handed to the robot's tasks.
void observe_altimeter(RunState& run, RobotRun& robot) {
  if (!robot.altimeter || !robot.altimeter->due(run.scheduler.now())) return;
  const sim::BodyState body = run.world->body_state(robot.body);
  const Eigen::Vector3d down = body.pose.orientation.normalized() * Eigen::Vector3d(0, 0, -1);
  const std::optional<double> range = run.world->ray_distance(body.pose.position, down, 2.0 * robot.altimeter->params().max_range_m);
  const robots::AltimeterReading reading = robot.altimeter->read(run.scheduler.now(), range);
  run.trace.record(reading.time, robot.config->name, "altimeter", {reading.range_m.value_or(-1.0)});
  robot.account->charge(run.scheduler.now(), energy::range_reading_usage("altimeter", 1));
  reschedule_depletion(run, robot);
  if (!robot.alive) return;
  for (auto& slot : robot.task_slots) slot.task->on_altimeter(*slot.host, reading);
}

// Runs the robot's frame tasks with or without the label pass, in their configured order.
void run_frame_tasks(RunState& run, RobotRun& robot, bool with_labels) {
  for (auto& slot : robot.task_slots) {
    if (slot.kind->trigger != TaskTrigger::camera_frame || slot.kind->needs_labels != with_labels) continue;
    std::optional<StageTimer> timer;
    if (slot.kind->stage) timer.emplace(run.profile, *slot.kind->stage);
    slot.task->run(*slot.host);
  }
}

// Where a card can be in this frame: the label pass is drawn only there, since its readers use
// only the cards' pixels (TaskContext::labels).
render::PixelBox where_cards_can_be(const RunState& run, const render::CameraParams& camera, const Eigen::Isometry3d& pose) {
  render::PixelBox cards;
  for (const auto& p : run.scene.primitives)
    if (p.class_id > 0)
      if (const auto box = render::covered_box(p, camera, pose)) cards = cards.united(*box);
  return cards;
}

// One exposure: render what the camera sees now, add its noise, pay for the pixels read, then
// the frame tasks: those without the label pass, then the pass when a task wants it, then those
// that need it.
void expose_camera(RunState& run, RobotRun& robot) {
  if (!robot.alive) return;
  compose(run, robot);
  const auto& setup = *robot.config->camera;
  robot.frame_pose = camera_pose(run, robot);
  const render::Exposure e = [&] {
    const StageTimer timer(run.profile, Stage::camera);
    return render::expose(run.scene, setup.config, *robot.camera, robot.frame_pose, robot.frame);
  }();
  robot.pixels_read += static_cast<std::int64_t>(e.counts.pixels_read);
  robot.last_frame_hash = e.frame_hash;
  run.trace.record(run.scheduler.now(), robot.config->name, "frame",
                   {static_cast<double>(robot.exposures), robot.camera->noise.walk.sigma});
  run.trace.state().add_u64(e.frame_hash);
  write_frame_outputs(run, robot);
  ++robot.exposures;
  robot.account->charge(run.scheduler.now(), energy::pixel_read_usage("camera", static_cast<std::int64_t>(e.counts.pixels_read)));
  reschedule_depletion(run, robot);
  if (!robot.alive) return;
  run_frame_tasks(run, robot, false);
  bool wanted = false;
  if (std::none_of(robot.task_slots.begin(), robot.task_slots.end(), [](const TaskSlot& s) { return s.kind->needs_labels; })) return;
  {
    const StageTimer timer(run.profile, Stage::label_pass);
    for (const auto& slot : robot.task_slots)
      if (slot.kind->needs_labels && slot.task->wants_labels(*slot.host)) {
        wanted = true;
        break;
      }
    if (!wanted) return;
    const render::PixelBox cards = where_cards_can_be(run, setup.config.camera, robot.frame_pose);
    render::render_labels(run.scene, setup.config.camera, robot.frame_pose, /*with_depth=*/false, robot.labels, &cards);
  }
  run_frame_tasks(run, robot, true);
}

void start_robot(RunState& run, RobotRun& robot, const RobotConfig& config) {
  robot.config = &config;
  robot.model = make_robot_model(*run.world, config);
  robot.body = robot.model->body();
  robot.account = config.battery ? std::make_unique<energy::EnergyAccount>(config.prices, *config.battery)
                                 : std::make_unique<energy::EnergyAccount>(config.prices);
  robot.account->on_depleted([&run, &robot](sim::Time at) { on_depleted(run, robot, at); });
  robot.radio_loss = std::make_unique<sim::RandomStream>(run.config->seed, "robot/" + config.name + "/radio/loss");
  if (config.imu) {
    robot.imu.emplace(config.imu->params, sim::RandomStream(run.config->seed, "robot/" + config.name + "/imu"));
    if (config.imu->power_w > 0.0) robot.account->set_draw(0, energy::Category::sensing, "imu", config.imu->power_w);
  }
  if (config.altimeter) robot.altimeter.emplace(*config.altimeter, sim::RandomStream(run.config->seed, "robot/" + config.name + "/altimeter"));
  if (config.camera) robot.camera.emplace(render::start_camera(config.camera->config, run.config->seed, "robot/" + config.name + "/camera"));
  if (config.prices.idle_power_w > 0.0) robot.account->set_draw(0, energy::Category::idle, "base", config.prices.idle_power_w);
  if (config.prices.actuator_static_power_w > 0.0)
    for (const auto& w : robot.model->actuator_work())
      robot.account->set_draw(0, energy::Category::actuation, w.component, config.prices.actuator_static_power_w);
  reschedule_depletion(run, robot);
}

// The world, the robots and the static scene: what a run and a snapshot both start from.
void build_world(RunState& run, const ScenarioConfig& config, bool with_scene) {
  run.world = std::make_unique<sim::World>(config.physics);
  for (const auto& o : config.obstacles) run.world->add_obstacle(o);
  run.robots.resize(config.robots.size());
  for (std::size_t i = 0; i < config.robots.size(); ++i) start_robot(run, run.robots[i], config.robots[i]);
  for (const auto& robot : run.robots) run.robot_bodies.push_back(robot.body);
  if (config.shared_channel) {
    run.channel.emplace();
    for (auto& robot : run.robots) robot.channel = &*run.channel;
  }
  if (has_camera(config) || with_scene) run.static_scene = build_static_scene(config);
}

}  // namespace

struct ScenarioRun::Impl {
  Impl(const ScenarioConfig& config, const RunOptions& options);
  void advance_until(sim::Time end);
  RunResult finish();

  const std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  const ScenarioConfig& config;
  const RunOptions options;
  RunState run;
  StageProfile profile;
  std::optional<StageTimer> setup_timer;
  std::optional<StagedOutputDir> out;
  RunResult result;
  std::string failure;
  bool interrupted = false;
  bool broken = false;    // a failure or interruption was thrown: the run cannot go on
  bool finished = false;  // finish() ran
  std::int64_t steps = 0;
};

ScenarioRun::Impl::Impl(const ScenarioConfig& scenario, const RunOptions& run_options) : config(scenario), options(run_options) {
  namespace fs = std::filesystem;
  if (options.snapshot) throw std::logic_error("ScenarioRun: a snapshot is run_scenario's");
  run.config = &config;
  if (options.profile) run.profile = &profile;
  setup_timer.emplace(run.profile, Stage::setup);
  build_world(run, config, /*with_scene=*/false);
  const bool any_camera = has_camera(config);

  // Every output goes into a staging folder, swapped into the output folder only when the run
  // succeeded (scenarios/run/output_dir.hpp); on any failure or interruption `out` removes it.
  out.emplace(options.out_dir);
  if (config.outputs.frames > 0 && any_camera) {
    run.frames_dir = out->staged("frames");
    for (const auto& r : config.robots)
      if (r.camera) fs::create_directories(fs::path(run.frames_dir) / r.name);
  }
  if (config.outputs.kitti && any_camera) {
    run.kitti.emplace(out->staging());
    for (std::size_t i = 0; i < config.robots.size(); ++i)
      if (config.robots[i].camera) run.kitti->add_camera(i, config.robots[i].name, config.robots[i].camera->config.camera.intrinsics);
  }
  result.report_path = (fs::path(options.out_dir) / "report.json").string();
  if (options.write_trace) {
    result.trace_path = (fs::path(options.out_dir) / "trace.jsonl").string();
    run.trace.write_jsonl(out->staged("trace.jsonl"));
  }
  for (auto& robot : run.robots) {
    robot.energy_csv.emplace(out->staged("energy_" + robot.config->name + ".csv"), std::size_t{16} << 10);
    robot.energy_csv->write(energy::energy_csv_header());
  }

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
    if (!step_world(run, failure)) return;
    for (auto& robot : run.robots) {
      if (!robot.alive) continue;
      robot.model->after_step();
      charge_actuation(run, robot);
      observe_imu(run, robot);
      observe_altimeter(run, robot);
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
                                                         [this, r] { expose_camera(run, *r); }, kPriorityCamera));
    }
  }
}

// A guard inside an event (a non-finite VO pose or network output) throws SimulationFailure; a
// robot model or the energy books meeting a non-finite value throw sim::NumericDivergence, and
// a total beyond what int64 can hold std::overflow_error. Either way the run stops there and
// fails like physics divergence.
void ScenarioRun::Impl::advance_until(sim::Time end) {
  if (broken) throw std::logic_error("the run failed or was interrupted: it cannot go on");
  if (finished) throw std::logic_error("the run has finished");
  setup_timer.reset();
  if (run.tasks_finished) return;  // every mission ended: nothing more happens
  broken = true;  // until the events ran without a throw
  try {
    run.scheduler.run_until(std::min(end, config.duration));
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
  broken = false;
}

RunResult ScenarioRun::Impl::finish() {
  advance_until(config.duration);
  finished = true;
  const sim::Time end = run.scheduler.now();
  for (auto& robot : run.robots) {
    robot.account->advance(end);
    const auto& ledger = robot.account->ledger();
    std::vector<double> totals;
    for (auto c : energy::kAllCategories) totals.push_back(joules(ledger.category_total(c)));
    run.trace.record(end, robot.config->name, "energy", totals);
  }

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t i = 0; i < run.robots.size(); ++i) {
    RunOutputs outputs(run, *out, i);
    robots.push_back(robot_json(run, i, outputs));
  }
  result.report = run_report(run, std::move(robots), end, wall_s);
  if (run.profile) result.report["profile"] = profile_json(profile, wall_s);
  if (auto where = first_non_finite(result.report, ""))
    throw SimulationFailure("a result is not a finite number (report.json " + *where +
                            "): a diverged estimate or network output; no report written");
  for (RobotRun& robot : run.robots) robot.energy_csv->flush();
  run.trace.close();
  if (run.kitti) run.kitti->finish();
  write_file_atomic(out->staged("report.json"), result.report.dump(2) + "\n");
  if (options.before_commit) options.before_commit(out->staging());
  // A signal that came after the last event still means: nothing written.
  if (options.interrupt && options.interrupt->load())
    throw Interrupted("interrupted at t = " + std::to_string(sim::to_seconds(end)) + " s, while writing the outputs; nothing written");
  out->commit();
  return std::move(result);
}

ScenarioRun::ScenarioRun(const ScenarioConfig& config, const RunOptions& options) : impl_(std::make_unique<Impl>(config, options)) {}
ScenarioRun::~ScenarioRun() = default;
void ScenarioRun::advance_until(sim::Time end) { impl_->advance_until(end); }
sim::Time ScenarioRun::now() const { return impl_->run.scheduler.now(); }
bool ScenarioRun::ended() const { return impl_->run.tasks_finished || now() >= impl_->config.duration; }
RunState& ScenarioRun::state() { return impl_->run; }
RunResult ScenarioRun::finish() { return impl_->finish(); }

RunResult run_scenario(const ScenarioConfig& config, const RunOptions& options) {
  if (options.snapshot) {
    RunState run;
    run.config = &config;
    build_world(run, config, /*with_scene=*/true);
    return take_snapshot(run, *options.snapshot);
  }
  ScenarioRun run(config, options);
  return run.finish();
}

}  // namespace mite::scenarios
