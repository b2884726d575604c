#include "scenarios/report/report_json.hpp"

#include <cmath>

#include "energy/units.hpp"
#include "mite/build_info.hpp"
#include "render/context.hpp"

namespace mite::scenarios {
namespace {

using nlohmann::json;

double joules(energy::Femtojoules fj) { return energy::joules_from_femtojoules(fj); }

json pose_json(const sim::BodyState& s) {
  const auto& p = s.pose.position;
  const auto& q = s.pose.orientation;
  return {{"position_m", {p.x(), p.y(), p.z()}},
          {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"linear_velocity_m_s", {s.linear_velocity.x(), s.linear_velocity.y(), s.linear_velocity.z()}}};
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


json camera_json(const RobotRun& robot) {
  if (!robot.config->camera) return nullptr;
  const auto& in = robot.config->camera->config.camera.intrinsics;
  return {{"width", in.width}, {"height", in.height}, {"frames", robot.exposures}, {"pixels_read", robot.pixels_read},
          {"last_frame_hash", sim::hex64(robot.last_frame_hash)}};
}

// The missions' outcome, first in report.json: every robot's mission row (robots[].mission)
// without its top-down map, and whether all succeeded; null without a mission.
json mission_summary_json(const json& robots) {
  json rows = json::array();
  bool success = true;
  for (const auto& robot : robots)
    if (robot.contains("mission"))
      for (json row : robot["mission"]) {
        row.erase("top_down");
        row["robot"] = robot["name"];
        success = success && row["success"].get<bool>();
        rows.push_back(std::move(row));
      }
  if (rows.empty()) return nullptr;
  return {{"success", success}, {"robots", rows}};
}

}  // namespace

json robot_json(const RunState& run, std::size_t index, TaskOutputs& outputs) {
  const RobotRun& robot = run.robots[index];
  json row = {{"id", index},
              {"name", robot.config->name},
              {"kind", robot.config->kind},
              {"final", pose_json(run.world->body_state(robot.body))},
              {"energy", energy_json(*robot.account)},
              {"battery", battery_json(*robot.account)},
              {"tasks", tasks_json(robot)},
              {"camera", camera_json(robot)},
              {"energy_csv", "energy_" + robot.config->name + ".csv"}};
  // Every kind's section is there, empty when the robot has no task of that kind.
  for (const TaskKind& kind : task_kinds())
    if (!kind.report_section.empty()) row[kind.report_section] = json::array();
  for (const TaskSlot& slot : robot.task_slots)
    if (!slot.kind->report_section.empty())
      if (json task = slot.task->report(outputs); !task.is_null()) row[slot.kind->report_section].push_back(std::move(task));
  return row;
}

json run_report(const RunState& run, json robots, sim::Time end, double wall_s) {
  const ScenarioConfig& config = *run.config;
  energy::Femtojoules base_station_fj = 0;
  for (const RobotRun& robot : run.robots)
    for (const auto& t : robot.tasks) base_station_fj = energy::checked_add(base_station_fj, t.tally().base_station);
  json renderer = nullptr;
  if (run.static_scene) {
    const auto& driver = render::driver_info();
    renderer = {{"vendor", driver.vendor}, {"renderer", driver.renderer}, {"version", driver.version}, {"environment", driver.environment}};
  }
  const double sim_s = sim::to_seconds(end);
  // Every file the scenario named and the loader read: its key, resolved path and sha256.
  json inputs = json::array();
  for (const InputFileRecord& f : config.input_files) inputs.push_back({{"key", f.key}, {"path", f.path}, {"sha256", f.sha256}});
  return {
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
      {"mission", mission_summary_json(robots)},
      {"robots", std::move(robots)},
      {"base_station", {{"energy_j", joules(base_station_fj)}, {"channel", channel_json(run.channel, end)}}},
      {"renderer", renderer},
  };
}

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


}  // namespace mite::scenarios
