#include "simulation.hpp"

#include <stdexcept>

#include "energy/units.hpp"
#include "render/exposure.hpp"
#include "robots/camera_mount.hpp"
#include "scenarios/run/run_state.hpp"
#include "scenarios/run/scene_builder.hpp"

namespace mite::python {
namespace {

double joules(energy::Femtojoules fj) { return energy::joules_from_femtojoules(fj); }

std::array<double, 3> array3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

Simulation::Simulation(const ScenarioInput& input, const std::string& out_dir) : config_(load_config(input)) {
  scenarios::RunOptions options;
  options.out_dir = out_dir;
  run_ = std::make_unique<scenarios::ScenarioRun>(config_, options);
  imu_.resize(config_.robots.size());
  control_ = std::make_unique<RobotControl>(run_->state());
  scenarios::RunState* state = &run_->state();
  state->imu_observer = [this, state](const scenarios::RobotRun& robot, const robots::ImuSample& sample) {
    imu_[static_cast<std::size_t>(&robot - state->robots.data())].push_back(
        ImuReading{sample.time, array3(sample.specific_force_m_s2), array3(sample.angular_rate_rad_s)});
  };
}

Simulation::~Simulation() = default;

void Simulation::advance_until(std::int64_t t_ns) {
  if (finished_) throw std::logic_error("the simulation has finished");
  run_->advance_until(t_ns);
}

std::int64_t Simulation::now_ns() const { return run_->now(); }

std::uint64_t Simulation::trace_hash() const { return run_->state().trace.hash(); }

nlohmann::json Simulation::finish() {
  if (finished_) throw std::logic_error("the simulation has finished");
  finished_ = true;
  return run_->finish().report;
}

const scenarios::RobotRun& Simulation::robot(std::size_t index) const {
  if (index >= config_.robots.size()) throw std::out_of_range("robot index " + std::to_string(index) + " out of range");
  return run_->state().robots[index];
}

const scenarios::RobotRun& Simulation::camera_robot(std::size_t index) const {
  const scenarios::RobotRun& r = robot(index);
  if (!r.camera) throw std::invalid_argument("robot \"" + r.config->name + "\" has no camera (/robots/" + std::to_string(index) + "/camera)");
  return r;
}

const std::string& Simulation::robot_name(std::size_t index) const { return robot(index).config->name; }

std::array<double, 13> Simulation::true_state(std::size_t index) const {
  const auto s = run_->state().world->body_state(robot(index).body);
  return {s.pose.position.x(),      s.pose.position.y(),      s.pose.position.z(),      s.pose.orientation.w(),
          s.pose.orientation.x(),   s.pose.orientation.y(),   s.pose.orientation.z(),   s.linear_velocity.x(),
          s.linear_velocity.y(),    s.linear_velocity.z(),    s.angular_velocity.x(),   s.angular_velocity.y(),
          s.angular_velocity.z()};
}

bool Simulation::has_camera(std::size_t index) const { return robot(index).camera.has_value(); }
std::int64_t Simulation::exposures(std::size_t index) const { return robot(index).exposures; }
const render::Image& Simulation::latest_frame(std::size_t index) const { return camera_robot(index).frame; }

std::pair<render::Image, render::Image> Simulation::render_now(std::size_t index) const {
  const scenarios::RobotRun& r = camera_robot(index);
  const scenarios::RunState& state = run_->state();
  render::Scene scene;
  scenarios::compose_scene(*state.static_scene, config_, *state.world, state.robot_bodies, index, scene);
  const Eigen::Isometry3d pose = robots::world_from_camera(state.world->body_state(r.body).pose, r.config->camera->mount);
  render::CameraState camera = *r.camera;  // a copy: the run's noise state is not drawn from
  render::Image clean, noisy;
  render::expose(scene, r.config->camera->config, camera, pose, noisy, &clean);
  return {std::move(clean), std::move(noisy)};
}

render::LabelImage Simulation::latest_labels(std::size_t index) const {
  const scenarios::RobotRun& r = camera_robot(index);
  if (r.exposures == 0) throw std::invalid_argument("robot \"" + r.config->name + "\" has taken no frame yet");
  const scenarios::RunState& state = run_->state();
  render::Scene scene;
  scenarios::compose_scene(*state.static_scene, config_, *state.world, state.robot_bodies, index, scene);
  render::LabelImage labels;
  render::render_labels(scene, r.config->camera->config.camera, r.frame_pose, /*with_depth=*/false, labels);
  return labels;
}

std::vector<ImuReading> Simulation::take_imu(std::size_t index) {
  robot(index);  // checks the index
  std::vector<ImuReading> out;
  out.swap(imu_[index]);
  return out;
}

nlohmann::json Simulation::energy(std::size_t index) const {
  const energy::EnergyAccount& account = *robot(index).account;
  const energy::Ledger& ledger = account.ledger();
  nlohmann::json by_category = nlohmann::json::object();
  for (auto c : energy::kAllCategories) by_category[std::string(energy::category_name(c))] = joules(ledger.category_total(c));
  nlohmann::json entries = nlohmann::json::array();
  for (const auto& e : ledger.entries())
    entries.push_back({{"category", std::string(energy::category_name(e.category))}, {"component", e.component},
                       {"unit", std::string(energy::unit_name(e.unit))}, {"count", e.count}, {"energy_j", joules(e.energy)}});
  nlohmann::json battery = nullptr;
  if (account.has_battery()) {
    const auto depleted = account.depleted_at();
    battery = {{"capacity_j", joules(account.capacity())}, {"remaining_j", joules(account.remaining())},
               {"fraction", account.battery_fraction()},
               {"depleted_at_s", depleted ? nlohmann::json(sim::to_seconds(*depleted)) : nlohmann::json(nullptr)}};
  }
  return {{"booked_until_s", sim::to_seconds(account.booked_until())}, {"total_j", joules(ledger.total())},
          {"by_category", by_category}, {"entries", entries}, {"battery", battery}};
}

std::shared_ptr<Submission> Simulation::submit(std::size_t index, const std::string& name, const energy::TaskWork& work,
                                               energy::PlacementPolicy policy, const energy::AdaptiveRule& rule) {
  if (finished_) throw std::logic_error("the simulation has finished");
  const scenarios::RobotRun& r = robot(index);
  for (const auto& t : r.config->tasks)
    if (t.name == name) throw std::invalid_argument("name \"" + name + "\": the robot's task /robots/" + std::to_string(index) + "/tasks has it");
  return user_tasks_.submit(run_->state(), index, name, work, policy, rule);
}

void Simulation::command(std::size_t robot, const scenarios::MotionCommand& command) {
  control().check_commandable(robot, command);
  run_->advance_until(run_->now());
  control_->command(robot, command);
}

RobotControl& Simulation::control() {
  if (finished_) throw std::logic_error("the simulation has finished");
  return *control_;
}

}  // namespace mite::python
