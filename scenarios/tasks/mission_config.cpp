#include "scenarios/tasks/mission_config.hpp"

#include <algorithm>
#include <cstdio>

#include "autonomy/classify/datasets.hpp"
#include "autonomy/classify/train_job.hpp"
#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {
namespace {

std::string xy_text(const Eigen::Vector2d& v) {
  char text[64];
  std::snprintf(text, sizeof text, "[%g, %g]", v.x(), v.y());
  return text;
}

bool inside(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return p.x() >= lo.x() && p.y() >= lo.y() && p.x() <= hi.x() && p.y() <= hi.y();
}

}  // namespace

void read_estimator_keys(ObjectReader& keys, EstimatorSettings& e) {
  e.buffer_s = keys.number("buffer_s", e.buffer_s, Range::left_open(0.0, 600.0));
  e.velocity_gain = keys.number("velocity_gain", e.velocity_gain, Range::closed(0.0, 1.0));
  e.height_gain = keys.number("height_gain", e.height_gain, Range::closed(0.0, 1.0));
  e.height_velocity_gain = keys.number("height_velocity_gain", e.height_velocity_gain, Range::closed(0.0, 1.0));
  e.poses = keys.choice("poses", "absolute", {"absolute", "displacement"}) == "displacement" ? PoseCorrection::displacement
                                                                                            : PoseCorrection::absolute;
}

MissionConfig read_mission(ObjectReader& t, TaskReadContext& context) {
  Problems& problems = context.problems;
  MissionConfig m;
  const std::string path = t.path();
  if (t.present() && !t.has("targets")) problems.add(path + "/targets", "missing required key (class names to search for)");
  m.target_names = t.strings("targets", {}, 64);
  if (t.has("targets") && m.target_names.empty()) problems.add(path + "/targets", "expected at least one class name");
  m.estimator.state_source = t.choice("state_source", "estimate", {"estimate", "truth"}) == "truth" ? StateSource::truth : StateSource::estimate;
  m.map = t.choice("map", "known", {"known", "bump"}) == "bump" ? MapMode::bump : MapMode::known;

  ObjectReader arena = t.object("arena");
  if (t.present() && !t.has("arena")) problems.add(path + "/arena", "missing required key ({\"min_m\": [x, y], \"max_m\": [x, y]})");
  m.arena_min_m = arena.vector2("min_m", m.arena_min_m, Range::closed(-1e4, 1e4));
  m.arena_max_m = arena.vector2("max_m", m.arena_max_m, Range::closed(-1e4, 1e4));
  arena.finish();
  if (m.arena_max_m.x() <= m.arena_min_m.x() || m.arena_max_m.y() <= m.arena_min_m.y())
    problems.add(path + "/arena/max_m", "expected above /arena/min_m on both axes, got " + xy_text(m.arena_max_m) + " against " +
                                             xy_text(m.arena_min_m));
  m.cell_m = t.number("cell_m", m.cell_m, Range::left_open(0.0, 10.0));
  const Eigen::Vector2d cells = (m.arena_max_m - m.arena_min_m) / m.cell_m;
  if (cells.x() * cells.y() > 4e6)
    problems.add(path + "/cell_m", "the arena would have " + std::to_string(cells.x() * cells.y()) +
                                       " cells (at most 4000000: use larger cells)");
  if (t.present() && !t.has("home_m")) problems.add(path + "/home_m", "missing required key ([x, y] in metres)");
  m.home_m = t.vector2("home_m", m.home_m, Range::closed(-1e4, 1e4));
  if (t.has("home_m") && !inside(m.home_m, m.arena_min_m, m.arena_max_m))
    problems.add(path + "/home_m", xy_text(m.home_m) + " is outside the arena " + xy_text(m.arena_min_m) + " .. " + xy_text(m.arena_max_m));
  m.home_tolerance_m = t.number("home_tolerance_m", m.home_tolerance_m, Range::left_open(0.0, 100.0));
  m.speed_m_s = t.number("speed_m_s", m.speed_m_s, Range::left_open(0.0, 100.0));
  m.goal_tolerance_m = t.number("goal_tolerance_m", m.goal_tolerance_m, Range::left_open(0.0, 100.0));
  m.clearance_m = t.number("clearance_m", m.clearance_m, Range::closed(0.0, 10.0));
  m.card_width_m = t.number("card_width_m", m.card_width_m, Range::left_open(0.0, 10.0));
  m.card_height_m = t.number("card_height_m", m.card_height_m, Range::closed(0.0, 10.0));
  m.camera_range_m = t.number("camera_range_m", m.camera_range_m, Range::left_open(0.0, 1000.0));
  m.min_cluster_cells = static_cast<int>(t.integer("min_cluster_cells", m.min_cluster_cells, 1, 1'000'000));
  m.min_goal_distance_m = t.number("min_goal_distance_m", m.min_goal_distance_m, Range::closed(0.0, 100.0));
  m.inspect_m = t.number("inspect_m", m.inspect_m, Range::closed(0.0, 10.0));

  ObjectReader finder = t.object("finder");
  m.frames_to_confirm = static_cast<int>(finder.integer("frames_to_confirm", m.frames_to_confirm, 1, 1000));
  m.min_confidence = finder.number("min_confidence", m.min_confidence, Range::closed(0.0, 1.0));
  m.merge_radius_m = finder.number("merge_radius_m", m.merge_radius_m, Range::left_open(0.0, 100.0));
  finder.finish();
  ObjectReader back = t.object("return");
  m.return_margin = back.number("margin", m.return_margin, Range::closed(0.0, 100.0));
  m.min_energy_per_m_j = back.number("min_energy_per_m_j", m.min_energy_per_m_j, Range::closed(0.0, 1e6));
  back.finish();
  ObjectReader bump = t.object("bump");
  m.back_off_m = bump.number("back_off_m", m.back_off_m, Range::left_open(0.0, 10.0));
  m.bump_radius_m = bump.number("radius_m", m.bump_radius_m, Range::left_open(0.0, 10.0));
  bump.finish();
  ObjectReader swarm = t.object("swarm");
  m.share_finds = swarm.boolean("share_finds", m.share_finds);
  m.sectors = static_cast<int>(swarm.integer("sectors", m.sectors, 1, 64));
  m.sector = static_cast<int>(swarm.integer("sector", m.sector, 0, 63));
  if (m.sector >= m.sectors)
    problems.add(path + "/swarm/sector", "expected below /swarm/sectors (" + std::to_string(m.sectors) + "), got " + std::to_string(m.sector));
  swarm.finish();
  ObjectReader estimator = t.object("estimator");
  read_estimator_keys(estimator, m.estimator);
  estimator.finish();

  if (context.camera) {
    const auto& in = context.camera->config.camera.intrinsics;
    m.camera_width = in.width;
    m.camera_height = in.height;
    m.fx = in.fx, m.fy = in.fy, m.cx = in.cx, m.cy = in.cy;
  } else {
    problems.add(path + "/kind", "a mission needs a camera on the robot (/robots/N/camera): it maps what it sees");
  }
  m.obstacles = context.scenario.obstacles;
  for (const CardConfig& c : context.scenario.cards) m.cards.push_back({c.name, c.pose.position, c.label});
  return m;
}

void link_mission(TaskConfig& task, const RobotConfig& robot, const std::string& path, Problems& problems) {
  MissionConfig& m = std::any_cast<MissionConfig&>(task.settings);
  if (task.policy != energy::PlacementPolicy::onboard)
    problems.add(path + "/placement", "a mission decides on board: expected \"onboard\"");
  if (robot.kind == "body")
    problems.add(path + "/kind", "a plain body cannot move on its own: a mission needs a rig, a quadrotor or a walker");
  else if (robot.control != ControlMode::mission)
    problems.add(path + "/kind", "the robot follows its script: set its \"control\" to \"mission\" for the mission to steer it");
  m.estimator.ground_robot = robot.kind == "rig" || robot.kind == "walker";
  const auto has_kind = [&](const std::string& kind) {
    return std::any_of(robot.tasks.begin(), robot.tasks.end(), [&](const TaskConfig& t) { return t.kind == kind; });
  };
  if (std::count_if(robot.tasks.begin(), robot.tasks.end(), [](const TaskConfig& t) { return t.kind == "mission"; }) > 1)
    problems.add(path + "/kind", "a robot has at most one mission");
  if (m.estimator.state_source == StateSource::estimate) {
    if (!has_kind("visual_odometry"))
      problems.add(path + "/state_source", "\"estimate\" needs a visual_odometry task on the robot (or use \"truth\")");
    if (!robot.imu)
      problems.add(path + "/state_source", "\"estimate\" needs the robot's IMU (set /robots/N/imu/enabled to true)");
  }
  const auto classify = std::find_if(robot.tasks.begin(), robot.tasks.end(), [](const TaskConfig& t) { return t.classify.has_value(); });
  if (classify == robot.tasks.end()) {
    problems.add(path + "/targets", "a search needs a classify task on the robot");
    return;
  }
  if (!classify->classify->classifier) return;  // its weights' problem is reported at its own path
  const nlohmann::json& metadata = classify->classify->classifier->metadata;
  const std::string dataset =
      metadata.contains("mite.dataset") && metadata["mite.dataset"].is_string() ? metadata["mite.dataset"].get<std::string>() : "";
  m.class_names = classify::dataset_class_names(dataset);
  m.targets.clear();
  for (std::size_t i = 0; i < m.target_names.size(); ++i) {
    const auto it = std::find(m.class_names.begin(), m.class_names.end(), m.target_names[i]);
    if (it == m.class_names.end()) {
      std::string message = "\"" + m.target_names[i] + "\" is not a class of the classifier's dataset (" +
                            (dataset.empty() ? std::string("unknown") : dataset) + ")";
      if (auto near = did_you_mean(m.target_names[i], m.class_names)) message += " (did you mean \"" + *near + "\"?)";
      problems.add(path + "/targets/" + std::to_string(i), message);
      continue;
    }
    const int id = static_cast<int>(it - m.class_names.begin());
    if (std::find(m.targets.begin(), m.targets.end(), id) != m.targets.end())
      problems.add(path + "/targets/" + std::to_string(i), "\"" + m.target_names[i] + "\" is listed twice");
    m.targets.push_back(id);
  }
}

}  // namespace mite::scenarios
