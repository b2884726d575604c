#include "scenarios/config/read_tasks.hpp"

#include "autonomy/navigate/slipd_mask_io.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {
namespace {

energy::PlacementPolicy policy_of(const std::string& name) {
  return energy::policy_from_name(name).value_or(energy::PlacementPolicy::onboard);
}

}  // namespace

std::vector<TaskConfig> read_tasks(ArrayReader tasks, const std::optional<CameraSetup>& camera, InputFiles& files,
                                   LoadedClassifiers& loaded, const ScenarioConfig& scenario, Problems& problems) {
  std::vector<std::string> kind_names;
  for (const TaskKind& kind : task_kinds()) kind_names.push_back(kind.name);
  TaskReadContext context{scenario, camera, files, loaded, problems};
  std::vector<TaskConfig> out;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    ObjectReader t = tasks.object(i);
    TaskConfig c;
    c.kind = t.required_choice("kind", kind_names);  // a kind's name even when the key is wrong
    const TaskKind& kind = task_kind(c.kind);
    const bool periodic = kind.trigger == TaskTrigger::period;
    c.name = t.string("name", periodic ? "task" + std::to_string(i) : c.kind);
    if (!usable_in_file_names(c.name)) problems.add(t.path() + "/name", file_name_problem(c.name));
    if (!periodic && !camera)
      problems.add(t.path() + "/kind", c.kind + " needs a camera on the robot (/robots/N/camera)");
    if (periodic) {
      c.period = sim::from_seconds(t.required_number("period_s", Range::left_open(1e-6, 1e6)));
      c.phase = sim::from_seconds(t.number("phase_s", 0.0, Range::closed(0.0, 1e6)));
    }
    kind.read(t, context, c);
    c.policy = policy_of(t.choice("placement", "onboard", {"onboard", "offload", "adaptive"}));
    ObjectReader a = t.object("adaptive");
    c.adaptive.min_battery_fraction = a.number("min_battery_fraction", c.adaptive.min_battery_fraction, Range::closed(0.0, 1.0));
    if (a.has("deadline_s")) c.adaptive.deadline = sim::from_seconds(a.number("deadline_s", 1.0, Range::left_open(0.0, 1e6)));
    else a.number("deadline_s", 1.0, Range::left_open(0.0, 1e6));
    c.adaptive.offload_only_if_cheaper = a.boolean("offload_only_if_cheaper", false);
    a.finish();
    t.finish();
    out.push_back(c);
  }
  return out;
}

void link_tasks(RobotConfig& robot, const std::string& robot_path, Problems& problems) {
  for (std::size_t t = 0; t < robot.tasks.size(); ++t)
    if (const TaskKind& kind = task_kind(robot.tasks[t].kind); kind.link)
      kind.link(robot.tasks[t], robot, robot_path + "/tasks/" + std::to_string(t), problems);
}

const char* to_string(ScaleSource source) {
  switch (source) {
    case ScaleSource::imu: return "imu";
    case ScaleSource::estimate: return "estimate";
    case ScaleSource::ground_plane: return "ground_plane";
    case ScaleSource::truth: break;
  }
  return "truth";
}

VisualOdometryConfig read_visual_odometry(ObjectReader& t, const std::optional<CameraSetup>& camera, InputFiles& files,
                                          Problems& problems) {
  const std::size_t before = problems.messages.size();
  VisualOdometryConfig vo;
  navigate::VoParams& p = vo.params;
  if (camera) {
    const auto& in = camera->config.camera.intrinsics;
    p.camera = navigate::PinholeIntrinsics{in.fx, in.fy, in.cx, in.cy};
  }
  const std::string detector = t.choice("detector", "fast_dt", {"fast", "fast_dt", "slipd"});
  p.detector.kind = *navigate::parse_detector_kind(detector);
  p.detector.fast.threshold = static_cast<int>(t.integer("fast_threshold", p.detector.fast.threshold, 1, 255));
  ObjectReader dt = t.object("dynamic_threshold");
  auto& d = detector == "slipd" ? p.detector.slipd_threshold : p.detector.dynamic_threshold;
  d.count_lo = static_cast<std::size_t>(dt.integer("count_lo", static_cast<std::int64_t>(d.count_lo), 0, 1'000'000));
  d.count_hi = static_cast<std::size_t>(dt.integer("count_hi", static_cast<std::int64_t>(d.count_hi), 0, 1'000'000));
  d.up_rate = dt.number("up_rate", d.up_rate, Range{1.0, 10.0, true, false});
  d.down_rate = dt.number("down_rate", d.down_rate, Range{0.0, 1.0, true, true});
  d.initial_threshold = dt.number("initial_threshold", d.initial_threshold, Range::positive());
  d.min_threshold = dt.number("min_threshold", d.min_threshold, Range::positive());
  d.max_threshold = dt.number("max_threshold", d.max_threshold, Range::positive());
  dt.finish();
  const std::string mask = t.string("slipd_mask", "");
  if (detector == "slipd") {
    if (mask.empty()) {
      problems.add(t.path() + "/slipd_mask", "missing: the slipd detector needs a mask file (mite train writes one)");
    } else {
      try {
        const auto bytes = files.read(t.path() + "/slipd_mask", mask, navigate::kMaxSlipdMaskBytes);
        p.detector.slipd_mask =
            navigate::parse_slipd_mask(std::string(bytes.begin(), bytes.end()), files.resolve(mask));
      } catch (const std::exception& e) {
        problems.add(t.path() + "/slipd_mask", e.what());
      }
    }
  }
  p.min_tracked = static_cast<std::size_t>(t.integer("min_tracked", 0, 0, 1'000'000));
  const std::string scale = t.choice("scale_source", "truth", {"truth", "imu", "estimate", "ground_plane"});
  vo.scale_source = scale == "imu"            ? ScaleSource::imu
                    : scale == "estimate"     ? ScaleSource::estimate
                    : scale == "ground_plane" ? ScaleSource::ground_plane
                                              : ScaleSource::truth;
  ObjectReader ground = t.object("ground_plane");
  if (ground.present() && vo.scale_source != ScaleSource::ground_plane)
    problems.add(ground.path(), "only with scale_source \"ground_plane\" (it is \"" + scale + "\")");
  navigate::GroundPlaneParams& g = p.ground_plane;
  g.min_depression_deg = ground.number("min_depression_deg", g.min_depression_deg, Range{0.0, 90.0, true, true});
  g.band = ground.number("band", g.band, Range::left_open(0.0, 1.0));
  g.min_points = static_cast<std::size_t>(ground.integer("min_points", static_cast<std::int64_t>(g.min_points), 1, 100'000));
  g.smoothing = ground.number("smoothing", g.smoothing, Range{0.0, 1.0, false, true});
  g.min_parallax_px = ground.number("min_parallax_px", g.min_parallax_px, Range::closed(0.0, 1000.0));
  const double camera_height = ground.number("camera_height_m", 0.0, Range::left_open(0.0, 10.0));
  if (ground.has("camera_height_m")) vo.camera_height_m = camera_height;
  ground.finish();
  ObjectReader klt = t.object("klt");
  p.klt.tracker = klt.choice("tracker", "mite", {"mite", "opencv"}) == "opencv" ? navigate::KltTracker::opencv
                                                                               : navigate::KltTracker::mite;
  p.klt.window = static_cast<int>(klt.integer("window", p.klt.window, 0, 101));
  p.klt.pyramid_levels = static_cast<int>(klt.integer("pyramid_levels", p.klt.pyramid_levels, 0, 8));
  p.klt.max_iterations = static_cast<int>(klt.integer("max_iterations", p.klt.max_iterations, 1, 1000));
  p.klt.epsilon = klt.number("epsilon", p.klt.epsilon, Range::left_open(0.0, 100.0));
  p.klt.max_error = klt.number("max_error", p.klt.max_error, Range::closed(0.0, 255.0));
  klt.finish();
  ObjectReader ransac = t.object("ransac");
  p.ransac.threshold_px = ransac.number("threshold_px", p.ransac.threshold_px, Range::positive());
  p.ransac.confidence = ransac.number("confidence", p.ransac.confidence, Range{0.0, 1.0, true, true});
  p.ransac.max_iterations = static_cast<int>(ransac.integer("max_iterations", p.ransac.max_iterations, 1, 1'000'000));
  ransac.finish();
  add_field_problems(problems, t.path(), before, p.validate());
  return vo;
}

}  // namespace mite::scenarios
