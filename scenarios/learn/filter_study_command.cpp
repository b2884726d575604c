#include "scenarios/learn/filter_study_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/locomote/filter_study.hpp"
#include "mite/build_info.hpp"
#include "scenarios/cli/exit_codes.hpp"
#include "scenarios/learn/filter_study_plot.hpp"
#include "scenarios/learn/json_document.hpp"
#include "scenarios/learn/quadrotor_transitions.hpp"
#include "scenarios/learn/read_model_settings.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/cli/seed_option.hpp"
#include "scenarios/config/read_robots.hpp"
#include "sim/sha256.hpp"

namespace mite::scenarios {
namespace {

constexpr const char* kPaperClaim =
    "Removing redundant datapoints from quadrotor dynamics data can improve validation set accuracy while reducing "
    "stored data by over 50%; filtering improves validation accuracy by up to 25% (M = 25 models per size, same "
    "validation set)";

struct FilterStudyExperiment {
  std::string name;
  std::uint64_t seed = 0;
  QuadrotorDataParams training;
  QuadrotorDataParams validation;
  locomote::FilterStudyParams study;
  ModelSettings model;
  std::string out_dir;
  std::string sha256;
  std::string source;
};

struct FilterStudyArgs {
  std::string path;
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
};

sim::Time read_time(ObjectReader& o, const std::string& key, double fallback_s) {
  const double s = o.number(key, fallback_s, Range::left_open(0.0, 3600.0));
  return sim::from_seconds(s > 0.0 ? s : fallback_s);
}

void check_multiple(Problems& problems, const std::string& path, sim::Time value, sim::Time step, const char* step_name) {
  if (value < step || value % step != 0)
    problems.add(path, std::string("expected a whole number (>= 1) of ") + step_name + " (" +
                           sim::format_number(sim::to_seconds(step)) + " s), got " +
                           sim::format_number(sim::to_seconds(value)));
}

void read_data(ObjectReader data, FilterStudyExperiment& e, Problems& problems) {
  QuadrotorDataParams& t = e.training;
  QuadrotorDataParams& v = e.validation;
  t.points = static_cast<int>(data.integer("training_points", 4000, 1, 1000000));
  v.points = static_cast<int>(data.integer("validation_points", 800, 1, 1000000));
  t.physics_dt = v.physics_dt = read_time(data, "physics_dt_s", 0.001);
  t.control_interval = v.control_interval = read_time(data, "control_interval_s", 0.01);
  t.command_hold = v.command_hold = read_time(data, "command_hold_s", 0.05);
  t.trial = read_time(data, "trial_s", 0.5);
  v.trial = read_time(data, "validation_trial_s", 2.0);
  t.attitude_sigma_rad = data.number("attitude_sigma_rad", 0.05, Range::closed(0.0, 0.5));
  v.attitude_sigma_rad = data.number("validation_attitude_sigma_rad", 0.15, Range::closed(0.0, 0.5));
  t.yaw_sigma_rad = v.yaw_sigma_rad = data.number("yaw_sigma_rad", 0.05, Range::closed(0.0, 0.5));
  t.thrust_sigma_fraction = data.number("thrust_sigma_fraction", 0.05, Range::closed(0.0, 0.3));
  v.thrust_sigma_fraction = data.number("validation_thrust_sigma_fraction", 0.1, Range::closed(0.0, 0.3));
  const std::string p = data.path();
  check_multiple(problems, p + "/control_interval_s", t.control_interval, t.physics_dt, "physics steps");
  check_multiple(problems, p + "/trial_s", t.trial, t.control_interval, "control intervals");
  check_multiple(problems, p + "/validation_trial_s", v.trial, v.control_interval, "control intervals");
  data.finish();
}

void read_study(ObjectReader study, const Json* raw, locomote::FilterStudyParams& s, int training_points,
                Problems& problems) {
  ArrayReader sizes = study.array("subset_sizes", 64);
  if (raw && raw->contains("subset_sizes") && (*raw)["subset_sizes"].is_array()) {
    s.subset_sizes.clear();
    const Json& list = (*raw)["subset_sizes"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Json& v = list[i];
      if (!v.is_number_integer() || v.get<std::int64_t>() < 1 || v.get<std::int64_t>() > 1000000) {
        problems.add(sizes.path() + "/" + std::to_string(i), "expected an integer in [1, 1000000], got " + describe_value(v));
        continue;
      }
      s.subset_sizes.push_back(static_cast<int>(v.get<std::int64_t>()));
    }
  }
  s.models_per_size = static_cast<int>(study.integer("models_per_size", s.models_per_size, 1, 1000));
  s.include_full_data = study.boolean("include_full_data", s.include_full_data);
  s.kmeans_iterations = static_cast<int>(study.integer("kmeans_iterations", s.kmeans_iterations, 1, 100000));
  s.standardise = study.boolean("standardise", s.standardise);
  const std::size_t before = problems.messages.size();
  study.finish();
  add_field_problems(problems, study.path(), before, s.validate_for(training_points));
}

FilterStudyExperiment load_experiment(const FilterStudyArgs& args) {
  const std::string text = read_document_file(args.path);
  Json doc = parse_document(text, args.path);
  std::vector<std::string> override_problems;
  for (const auto& argument : args.sets) {
    try {
      apply_pointer_override(doc, parse_override(argument), override_problems);
    } catch (const InputError& e) {
      for (const auto& p : e.problems()) override_problems.push_back(p);
    }
  }
  if (args.seed) doc["seed"] = *args.seed;
  if (!override_problems.empty()) throw InputError(override_problems);

  Problems problems;
  FilterStudyExperiment e;
  e.source = args.path;
  ObjectReader root(&doc, "", problems);
  e.name = root.string("name", "filter_study");
  e.seed = root.unsigned_integer("seed", 0);
  read_data(root.object("data"), e, problems);
  const Json* raw_study = doc.contains("study") && doc["study"].is_object() ? &doc["study"] : nullptr;
  read_study(root.object("study"), raw_study, e.study, e.training.points, problems);
  e.model = read_model_settings(root.object("model"), ModelKind::mlp, problems);
  ObjectReader outputs = root.object("outputs");
  e.out_dir = outputs.string("dir", "out/" + e.name);
  outputs.finish();
  root.finish();
  if (!problems.empty()) throw InputError(problems.messages);
  e.sha256 = sim::sha256_hex(doc.dump());
  return e;
}

const char* kind_name(locomote::SubsetKind kind) {
  switch (kind) {
    case locomote::SubsetKind::full: return "full";
    case locomote::SubsetKind::filtered: return "filtered";
    case locomote::SubsetKind::random: return "random";
  }
  return "?";
}

// Fraction of rows within `radius` (in standard deviations of the validation data, per column)
// of the hover state: how concentrated a dataset is near where every trial starts.
double near_hover_fraction(const locomote::Transitions& data, const locomote::Transitions& reference, double radius) {
  const Eigen::MatrixXd& s = data.states;
  const Eigen::RowVectorXd mean = reference.states.colwise().mean();
  const Eigen::RowVectorXd sd =
      ((reference.states.rowwise() - mean).array().square().colwise().sum() / static_cast<double>(reference.size()))
          .sqrt();
  Eigen::RowVectorXd hover = Eigen::RowVectorXd::Zero(s.cols());
  hover(s.cols() - 1) = 9.81;  // accelerometer z at hover reads +g
  long long near = 0;
  for (Eigen::Index i = 0; i < s.rows(); ++i)
    if ((((s.row(i) - hover).array() / sd.array().max(1e-12)).square().sum()) <= radius * radius) ++near;
  return static_cast<double>(near) / static_cast<double>(s.rows());
}

int run_filter_study_command(const FilterStudyArgs& args) {
  const FilterStudyExperiment e = load_experiment(args);
  const std::string out_dir = args.out_dir.empty() ? e.out_dir : args.out_dir;
  const auto started = std::chrono::steady_clock::now();
  const std::string stream = "experiment/filter_study";
  const locomote::Transitions training = collect_quadrotor_transitions(e.training, e.seed, stream + "/training");
  const locomote::Transitions validation = collect_quadrotor_transitions(e.validation, e.seed, stream + "/validation");
  sim::RandomStream rng(e.seed, stream + "/models");
  const std::vector<locomote::FilterStudyPoint> points =
      locomote::run_filter_study(training, validation, e.study, model_trainer(e.model), rng);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  Json rows = Json::array();
  std::string csv = "kind,size,models,mean_error,error_spread,training_macs,filter_macs\n";
  const locomote::FilterStudyPoint* full = nullptr;
  for (const auto& p : points)
    if (p.kind == locomote::SubsetKind::full) full = &p;
  for (const auto& p : points) {
    Json row = {{"kind", kind_name(p.kind)},
                {"size", p.size},
                {"validation_errors", p.validation_errors},
                {"mean_error", p.mean_error},
                {"error_spread", p.error_spread},
                {"training_macs", p.training_ops.multiply_accumulates},
                {"filter_macs", p.filter_ops.multiply_accumulates}};
    if (full && full->mean_error > 0.0) row["improvement_over_full"] = 1.0 - p.mean_error / full->mean_error;
    for (const auto& q : points)
      if (p.kind == locomote::SubsetKind::filtered && q.kind == locomote::SubsetKind::random && q.size == p.size &&
          q.mean_error > 0.0)
        row["improvement_over_random"] = 1.0 - p.mean_error / q.mean_error;
    rows.push_back(row);
    char line[256];
    std::snprintf(line, sizeof line, "%s,%d,%zu,%.9g,%.9g,%llu,%llu\n", kind_name(p.kind), p.size,
                  p.validation_errors.size(), p.mean_error, p.error_spread,
                  static_cast<unsigned long long>(p.training_ops.multiply_accumulates),
                  static_cast<unsigned long long>(p.filter_ops.multiply_accumulates));
    csv += line;
  }
  Json report;
  report["experiment"] = {{"name", e.name}, {"source", e.source}, {"sha256", e.sha256}};
  report["seed"] = e.seed;
  report["mite"] = {{"version", build_info::version}, {"build_type", build_info::build_type}, {"compiler", build_info::compiler}};
  report["data"] = {
      {"source", "robots::Quadrotor (Crazyflie class) in the simulator, attitude controller on random attitude commands"},
      {"state", {"gyro_x", "gyro_y", "gyro_z", "roll", "pitch", "yaw", "accel_x", "accel_y", "accel_z"}},
      {"action", {"thrust_cmd_0", "thrust_cmd_1", "thrust_cmd_2", "thrust_cmd_3"}},
      {"training_points", training.size()},
      {"validation_points", validation.size()},
      {"training_near_hover_fraction", near_hover_fraction(training, validation, 1.0)},
      {"validation_near_hover_fraction", near_hover_fraction(validation, validation, 1.0)}};
  report["model"] = model_kind_name(e.model.kind);
  report["models_per_size"] = e.study.models_per_size;
  report["error"] = "mean squared one-step prediction error per state value on the validation set";
  report["points"] = rows;
  report["paper"] = kPaperClaim;
  report["wall_time_s"] = wall_s;

  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const fs::path dir(out_dir);
  write_file_atomic((dir / "filter_study.json").string(), report.dump(2) + "\n");
  write_file_atomic((dir / "filter_study.csv").string(), csv);
  write_file_atomic((dir / "filter_study.svg").string(),
                    filter_study_svg(points, "Quadrotor dynamics: k-means filtered vs random subsets, M = " +
                                                 std::to_string(e.study.models_per_size)));
  std::printf("filter study %s: %lld training, %lld validation transitions, %d models per point, %.1f s wall\n",
              e.name.c_str(), static_cast<long long>(training.size()), static_cast<long long>(validation.size()),
              e.study.models_per_size, wall_s);
  for (const auto& p : points)
    std::printf("  %-8s %5d  error %.6g +- %.3g\n", kind_name(p.kind), p.size, p.mean_error, p.error_spread);
  std::printf("report       %s\n", (dir / "filter_study.json").string().c_str());
  return kExitOk;
}

}  // namespace

RegisteredCommand add_filter_study_command(CLI::App& app) {
  auto args = std::make_shared<FilterStudyArgs>();
  auto* cmd = app.add_subcommand("filter-study", "The paper's data-filtering experiment on simulated quadrotor "
                                                 "transitions: k-means filtered vs random subsets (docs/LEARNING.md)");
  cmd->add_option("EXPERIMENT", args->path, "Filter-study experiment JSON file")->required();
  cmd->add_option("--out", args->out_dir, "Output directory (default: the experiment's /outputs/dir, else out/NAME)");
  add_seed_option(cmd, args->seed, "Replace the experiment's /seed (an integer in [0, 2^64 - 1])");
  cmd->add_option("--set", args->sets, "Override one value before validation: /json/pointer=value (repeatable)")
      ->type_name("PTR=VALUE");
  return {cmd, [args] { return run_filter_study_command(*args); }};
}

}  // namespace mite::scenarios
