#include "scenarios/train/slipd_train.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "autonomy/navigate/fast_detector.hpp"
#include "autonomy/navigate/slipd_mask_io.hpp"
#include "mite/build_info.hpp"
#include "render/camera.hpp"
#include "render/exposure.hpp"
#include "render/renderer.hpp"
#include "robots/camera_mount.hpp"
#include "robots/waypoint_path.hpp"
#include "scenarios/config/json_reader.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/run/scene_builder.hpp"
#include "sim/random.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json parse_config(const std::string& path) {
  json doc;
  try {
    doc = parse_input_json(read_input_file(path, "training config"), path);
  } catch (const InputError& e) {  // a duplicate key or an underflow is named by its pointer: add the file
    std::vector<std::string> problems;
    for (const auto& p : e.problems())
      problems.push_back(p.rfind("/", 0) == 0 && p.rfind(path, 0) != 0 ? path + ": " + p : p);
    throw InputError(problems);
  }
  if (!doc.is_object()) throw InputError({path + ": expected a JSON object at the top level"});
  return doc;
}

// Seeds of the random 8-tap baseline masks (fixed, so every trained mask meets the same ones).
constexpr std::uint64_t kFirstRandomMaskSeed = 1000;

}  // namespace

bool is_slipd_train_config(const std::string& path) {
  const json doc = parse_config(path);
  const auto it = doc.find("kind");
  if (it == doc.end()) return false;
  if (it->is_string() && *it == "slipd") return true;
  throw InputError({path + ": /kind: expected \"slipd\" (a Leaky-SLIPD config; a classifier config has no /kind), got " +
                    describe_value(*it)});
}

SlipdTrainConfig read_slipd_train_config(const std::string& path, std::set<std::string>* key_patterns) {
  const json doc = parse_config(path);
  Problems problems;
  problems.key_patterns = key_patterns;
  SlipdTrainConfig c;
  c.source = path;
  ObjectReader root(&doc, "", problems);
  root.required_choice("kind", {"slipd"});
  const std::string scenario = root.string("scenario", "");
  if (scenario.empty())
    problems.add("/scenario", root.has("scenario") ? "expected a scenario file name, got \"\""
                                                   : "missing: the scenario whose world is rendered");
  c.robot = root.string("robot", "");
  c.output_directory = root.string("output", c.output_directory);
  if (root.has("output") && c.output_directory.empty()) problems.add("/output", "expected a folder name, got \"\"");

  ObjectReader views = root.object("views");
  c.frames = static_cast<int>(views.integer("frames", c.frames, 2, 10000));
  c.pair_gap = static_cast<int>(views.integer("pair_gap", c.pair_gap, 1, 10000));
  c.start_s = views.number("start_s", c.start_s, Range::non_negative());
  const bool has_end = views.has("end_s");
  c.end_s = views.number("end_s", c.end_s, Range::non_negative());
  c.points_per_pair = static_cast<int>(views.integer("points_per_pair", c.points_per_pair, 1, 100000));
  c.pixels = views.choice("pixels", c.pixels, {"random", "fast_corners"});
  c.fast_threshold = static_cast<int>(views.integer("fast_threshold", c.fast_threshold, 1, 255));
  views.finish();
  if (c.pair_gap + 2 > c.frames)
    problems.add("/views/pair_gap", "expected at most /views/frames - 2 = " + std::to_string(c.frames - 2) +
                                        " (the views between the training views give the held-out pairs), got " +
                                        std::to_string(c.pair_gap));

  ObjectReader corr = root.object("correspondences");
  c.transfer.relative_depth_tolerance = corr.number("relative_depth_tolerance", c.transfer.relative_depth_tolerance, Range::closed(0, 1));
  c.transfer.absolute_depth_tolerance_m =
      corr.number("absolute_depth_tolerance_m", c.transfer.absolute_depth_tolerance_m, Range::closed(0, 1));
  corr.finish();

  ObjectReader training = root.object("training");
  const std::size_t before = problems.messages.size();
  auto& t = c.training;
  t.patch_size = static_cast<int>(training.integer("patch_size", t.patch_size, 3, 31));
  t.leak = training.number("leak", t.leak, Range{0.0, 1.0, false, true});
  t.l1_weight = training.number("l1_weight", t.l1_weight, Range::closed(0, 1e3));
  t.kl_weight = training.number("kl_weight", t.kl_weight, Range::closed(0, 1e3));
  t.learning_rate = training.number("learning_rate", t.learning_rate, Range::left_open(0, 1e3));
  t.epochs = static_cast<int>(training.integer("epochs", t.epochs, 0, 100000));
  t.finetune_epochs = static_cast<int>(training.integer("finetune_epochs", t.finetune_epochs, 0, 100000));
  t.batch_size = static_cast<int>(training.integer("batch_size", t.batch_size, 2, 1000000));
  t.nonzeros = static_cast<int>(training.integer("nonzeros", t.nonzeros, 1, 961));
  t.seed = training.unsigned_integer("seed", t.seed);
  training.finish();
  add_field_problems(problems, "/training", before, t.validate());

  ObjectReader evaluation = root.object("evaluation");
  c.random_masks = static_cast<int>(evaluation.integer("random_masks", c.random_masks, 1, 1000));
  c.keep = static_cast<int>(evaluation.integer("keep", c.keep, 1, 100000));
  c.radius_px = evaluation.number("radius_px", c.radius_px, Range::left_open(0, 100));
  evaluation.finish();
  c.progress = root.boolean("progress", c.progress);
  root.finish();
  if (!problems.empty()) {
    std::vector<std::string> messages;
    for (const auto& m : problems.messages) messages.push_back(path + ": " + m);
    throw InputError(messages);
  }

  // The scenario, relative to the config's folder.
  c.scenario_path = fs::path(scenario).is_absolute() ? scenario : (fs::path(path).parent_path() / scenario).string();
  ScenarioConfig loaded;
  try {
    loaded = load_scenario_file(c.scenario_path);
  } catch (const InputError& e) {
    std::vector<std::string> messages;
    for (const auto& m : e.problems()) messages.push_back(path + ": /scenario: " + m);
    throw InputError(messages);
  }
  std::vector<std::string> later;
  const RobotConfig* robot = nullptr;
  for (std::size_t i = 0; i < loaded.robots.size() && !robot; ++i) {
    const RobotConfig& r = loaded.robots[i];
    if (c.robot.empty() ? r.camera.has_value() : r.name == c.robot) {
      robot = &r;
      c.robot_index = i;
    }
  }
  if (!robot) {
    later.push_back(path + ": /robot: " + (c.robot.empty() ? std::string("the scenario has no robot with a camera")
                                                            : "the scenario has no robot \"" + c.robot + "\""));
  } else if (!robot->camera) {
    later.push_back(path + ": /robot: robot \"" + robot->name + "\" has no camera");
  } else if (robot->kind != "rig") {
    later.push_back(path + ": /robot: robot \"" + robot->name + "\" is a " + robot->kind +
                    "; the views follow a rig's waypoint path (kind \"rig\")");
  }
  const double duration = sim::to_seconds(loaded.duration);
  if (!has_end) c.end_s = duration;
  if (c.end_s > duration)
    later.push_back(path + ": /views/end_s: expected at most the scenario's duration " + std::to_string(duration) + " s");
  if (!(c.start_s < c.end_s))
    later.push_back(path + ": /views/start_s: expected less than /views/end_s (" + std::to_string(c.end_s) + " s)");
  if (!later.empty()) throw InputError(later);
  c.scenario = std::make_shared<const ScenarioConfig>(std::move(loaded));
  return c;
}

namespace {

struct View {
  cv::Mat image;  // the noisy frame, as the camera delivers it
  navigate::DepthView depth;
};

// Renders the robot's camera at each time along its rig path, with the camera's noise drawn from
// the stream "train/slipd/<stream>/noise" under the training seed.
std::vector<View> render_views(const SlipdTrainConfig& c, const StaticScene& scene, const std::vector<double>& times,
                               const std::string& stream) {
  const RobotConfig& robot = c.scenario->robots[c.robot_index];
  const CameraSetup& camera = *robot.camera;
  render::CameraState state = render::start_camera(camera.config, c.training.seed, "train/slipd/" + stream);
  std::vector<View> views;
  render::Image frame;
  render::LabelImage labels;
  for (double t : times) {
    const robots::PathSample s = robots::path_at(robot.rig.path, sim::from_seconds(t));
    const Eigen::Isometry3d world_from_camera = robots::world_from_camera(sim::Pose{s.position_m, s.orientation}, camera.mount);
    render::expose(scene.scene, camera.config, state, world_from_camera, frame);
    render::render_labels(scene.scene, camera.config.camera, world_from_camera, /*with_depth=*/true, labels);
    View v;
    v.image = cv::Mat(frame.height, frame.width, CV_8UC1, frame.pixels.data()).clone();
    v.depth.depth = cv::Mat(labels.height, labels.width, CV_32FC1, labels.depth_m.data()).clone();
    v.depth.world_from_optical = world_from_camera * Eigen::Isometry3d(render::body_from_optical());
    views.push_back(std::move(v));
  }
  return views;
}

std::string number_text(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

json objective_json(const navigate::SlipdObjective& o) {
  return {{"total", o.total}, {"score_difference", o.score_difference}, {"l1", o.l1}, {"kl", o.kl}};
}

struct PooledRepeatability {
  std::size_t testable = 0, repeated = 0;
  double rate() const { return testable == 0 ? 0.0 : static_cast<double>(repeated) / static_cast<double>(testable); }
};

}  // namespace

SlipdTrainOutcome run_slipd_training(const SlipdTrainConfig& c, std::ostream& log) {
  const RobotConfig& robot = c.scenario->robots[c.robot_index];
  const auto& in = robot.camera->config.camera.intrinsics;
  const navigate::PinholeIntrinsics camera{in.fx, in.fy, in.cx, in.cy};
  const StaticScene scene = build_static_scene(*c.scenario);

  // Training views at t_k = start + k * step; held-out views half-way between them.
  const double step = (c.end_s - c.start_s) / (c.frames - 1);
  std::vector<double> train_times, heldout_times;
  for (int k = 0; k < c.frames; ++k) train_times.push_back(c.start_s + k * step);
  for (int k = 0; k + 1 < c.frames; ++k) heldout_times.push_back(c.start_s + (k + 0.5) * step);
  const std::vector<View> train_views = render_views(c, scene, train_times, "train_camera");
  const std::vector<View> heldout_views = render_views(c, scene, heldout_times, "heldout_camera");

  // Ground-truth correspondences of random pixels, then the patch pairs around them.
  const int r = c.training.patch_size / 2;
  navigate::TransferParams transfer = c.transfer;
  transfer.border_px = r + 0.5;  // the patch around the rounded pixel stays inside b
  sim::RandomStream points_rng(c.training.seed, "train/slipd/points");
  navigate::PatchPairs pairs;
  pairs.patch_size = c.training.patch_size;
  std::size_t sampled = 0, no_depth = 0, behind = 0, outside = 0, occluded = 0;
  for (int k = 0; k + c.pair_gap < c.frames; ++k) {
    const View& a = train_views[static_cast<std::size_t>(k)];
    const View& b = train_views[static_cast<std::size_t>(k + c.pair_gap)];
    std::vector<cv::Point2f> pixels;
    if (c.pixels == "fast_corners") {
      navigate::FastParams fast;
      fast.threshold = c.fast_threshold;
      fast.count_work = false;
      for (const cv::KeyPoint& k : navigate::strongest_keypoints(navigate::detect_fast(a.image, fast).keypoints,
                                                                 static_cast<std::size_t>(c.points_per_pair)))
        pixels.push_back(k.pt);
    } else {
      for (int i = 0; i < c.points_per_pair; ++i) {
        const auto x = static_cast<float>(points_rng.uniform_int(r, a.image.cols - 1 - r));
        const auto y = static_cast<float>(points_rng.uniform_int(r, a.image.rows - 1 - r));
        pixels.emplace_back(x, y);
      }
    }
    sampled += pixels.size();
    const navigate::Correspondences found = navigate::transfer_pixels(a.depth, b.depth, camera, pixels, transfer);
    no_depth += found.no_depth;
    behind += found.behind;
    outside += found.outside;
    occluded += found.occluded;
    const navigate::PatchPairs more = navigate::extract_patch_pairs(a.image, b.image, found.first, found.second, c.training.patch_size);
    pairs.first.insert(pairs.first.end(), more.first.begin(), more.first.end());
    pairs.second.insert(pairs.second.end(), more.second.begin(), more.second.end());
  }
  if (pairs.count() < 2)
    throw InputError({c.source + ": only " + std::to_string(pairs.count()) +
                      " patch pairs had a visible correspondence; give more /views/points_per_pair or views that overlap"});
  if (c.progress)
    log << "slipd: " << train_views.size() << " views, " << pairs.count() << " patch pairs from " << sampled << " pixels ("
        << occluded << " occluded, " << outside << " outside, " << no_depth << " without depth, " << behind << " behind)\n";

  SlipdTrainOutcome outcome;
  outcome.result = navigate::train_slipd(pairs, c.training);
  const navigate::SlipdTrainResult& result = outcome.result;
  std::string csv = "epoch,phase,total,score_difference,l1,kl\n";
  json history = json::array();
  for (std::size_t e = 0; e < result.history.size(); ++e) {
    const auto& o = result.history[e];
    const char* phase = e < static_cast<std::size_t>(c.training.epochs) ? "dense" : "finetune";
    csv += std::to_string(e + 1) + "," + phase + "," + number_text(o.total) + "," + number_text(o.score_difference) + "," +
           number_text(o.l1) + "," + number_text(o.kl) + "\n";
    json row = objective_json(o);
    row["epoch"] = e + 1;
    row["phase"] = phase;
    history.push_back(row);
    if (c.progress) {
      char line[160];
      std::snprintf(line, sizeof line, "slipd: epoch %zu (%s): loss %.6g (score difference %.6g, l1 %.4g, kl %.4g)\n", e + 1, phase,
                    o.total, o.score_difference, o.l1, o.kl);
      log << line;
    }
  }

  // Repeatability on the held-out pairs: the learned mask against random masks of the same size.
  // `detect` gives a view's keypoints; the `keep` strongest are compared.
  auto pooled_repeatability = [&](const auto& detect) {
    PooledRepeatability pooled;
    std::vector<std::vector<cv::KeyPoint>> keypoints;
    for (const View& v : heldout_views)
      keypoints.push_back(navigate::strongest_keypoints(detect(v.image), static_cast<std::size_t>(c.keep)));
    for (std::size_t k = 0; k + static_cast<std::size_t>(c.pair_gap) < heldout_views.size(); ++k) {
      const std::size_t l = k + static_cast<std::size_t>(c.pair_gap);
      const auto rep = navigate::keypoint_repeatability(keypoints[k], keypoints[l], heldout_views[k].depth, heldout_views[l].depth,
                                                        camera, c.radius_px, c.transfer);
      pooled.testable += rep.testable;
      pooled.repeated += rep.repeated;
    }
    return pooled;
  };
  auto repeatability = [&](const navigate::SlipdMask& mask) {
    return pooled_repeatability([&](const cv::Mat& image) { return navigate::detect_slipd(image, mask, -1e300).keypoints; });
  };
  const PooledRepeatability learned = repeatability(result.mask);
  // For scale: FAST's strongest corners (threshold 10, non-maximum suppression) on the same views.
  const PooledRepeatability fast = pooled_repeatability([](const cv::Mat& image) {
    navigate::FastParams params;
    params.threshold = 10;
    params.count_work = false;
    return navigate::detect_fast(image, params).keypoints;
  });
  json random_rows = json::array();
  double random_sum = 0.0, random_sq = 0.0, random_best = 0.0;
  for (int k = 0; k < c.random_masks; ++k) {
    const auto seed = kFirstRandomMaskSeed + static_cast<std::uint64_t>(k);
    const navigate::SlipdMask mask = navigate::random_sparse_mask(c.training.patch_size, c.training.nonzeros, c.training.leak, seed);
    const double rate = repeatability(mask).rate();
    random_rows.push_back({{"seed", seed}, {"repeatability", rate}});
    random_sum += rate;
    random_sq += rate * rate;
    random_best = std::max(random_best, rate);
  }
  const double n = static_cast<double>(c.random_masks);
  const double random_mean = random_sum / n;
  const double random_sd = c.random_masks > 1 ? std::sqrt(std::max(0.0, (random_sq - n * random_mean * random_mean) / (n - 1))) : 0.0;

  // Outputs, each written whole (temporary file, then rename).
  std::error_code ec;
  fs::create_directories(c.output_directory, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + c.output_directory + ": " + ec.message());
  outcome.mask_path = (fs::path(c.output_directory) / "mask.txt").string();
  outcome.report_path = (fs::path(c.output_directory) / "report.json").string();
  navigate::save_slipd_mask(outcome.mask_path, result.mask);
  write_file_atomic((fs::path(c.output_directory) / "training.csv").string(), csv);

  const std::size_t heldout_pairs = heldout_views.size() - static_cast<std::size_t>(c.pair_gap);
  outcome.report = {
      {"schema", "mite.slipd_training/1"},
      {"mite_version", build_info::version},
      {"build", {{"type", build_info::build_type}, {"compiler", build_info::compiler}}},
      {"config", c.source},
      {"scenario", {{"name", c.scenario->name}, {"sha256", c.scenario->sha256}, {"source", c.scenario_path}}},
      {"robot", robot.name},
      {"views", {{"training", train_views.size()}, {"heldout", heldout_views.size()}, {"pair_gap", c.pair_gap},
                 {"start_s", c.start_s}, {"end_s", c.end_s}}},
      {"correspondences", {{"sampled", sampled}, {"pairs", pairs.count()}, {"occluded", occluded}, {"outside", outside},
                           {"no_depth", no_depth}, {"behind", behind}}},
      {"training", {{"patch_size", c.training.patch_size}, {"leak", c.training.leak}, {"l1_weight", c.training.l1_weight},
                    {"kl_weight", c.training.kl_weight}, {"learning_rate", c.training.learning_rate}, {"epochs", c.training.epochs},
                    {"finetune_epochs", c.training.finetune_epochs}, {"batch_size", c.training.batch_size},
                    {"nonzeros", c.training.nonzeros}, {"seed", c.training.seed}, {"macs", result.training_macs}}},
      {"objective", {{"initial", objective_json(result.initial)}, {"dense", objective_json(result.dense)},
                     {"final", objective_json(result.final)}}},
      {"history", history},
      {"mask", {{"file", "mask.txt"}, {"nonzeros", result.mask.nonzero_count()},
                {"macs_per_pixel", result.mask.nonzero_count()}}},
      {"repeatability", {{"heldout_pairs", heldout_pairs}, {"keep", c.keep}, {"radius_px", c.radius_px},
                         {"learned", learned.rate()}, {"learned_testable", learned.testable},
                         {"random_mean", random_mean}, {"random_sd", random_sd}, {"random_best", random_best}, {"random", random_rows},
                         {"fast_threshold_10", fast.rate()}}},
  };
  write_file_atomic(outcome.report_path, outcome.report.dump(2) + "\n");
  if (c.progress) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "slipd: held-out repeatability %.3f (learned) vs %.3f +- %.3f (%d random %d-tap masks); FAST corners %.3f\n",
                  learned.rate(), random_mean, random_sd, c.random_masks, c.training.nonzeros, fast.rate());
    log << line;
  }
  return outcome;
}

int run_slipd_train_command(const std::string& path, std::ostream& log) {
  const SlipdTrainConfig config = read_slipd_train_config(path);
  const SlipdTrainOutcome outcome = run_slipd_training(config, log);
  std::printf("wrote %s (%zu non-zero taps), %s\n", outcome.mask_path.c_str(), outcome.result.mask.nonzero_count(),
              outcome.report_path.c_str());
  return 0;
}

}  // namespace mite::scenarios
