#include "scenarios/cli.hpp"

#include <signal.h>

#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "autonomy/classify/model_table.hpp"
#include "autonomy/classify/array_eval.hpp"
#include "autonomy/classify/train_job.hpp"
#include "mite/build_info.hpp"
#include "scenarios/command.hpp"
#include "scenarios/keypoints/slipd_train.hpp"
#include "scenarios/kitti_vo/kitti_vo_commands.hpp"
#include "scenarios/learn/learn_commands.hpp"
#include "scenarios/load.hpp"
#include "scenarios/output_dir.hpp"
#include "scenarios/progress.hpp"
#include "scenarios/seed_option.hpp"
#include "scenarios/training_view.hpp"
#include "scenarios/runner.hpp"
#include "sim/bounded_file.hpp"
#include "sim/numeric_divergence.hpp"
#include "sim/printable.hpp"
#include "scenarios/stage_profile.hpp"
#include "scenarios/sweep/commands.hpp"
#include "scenarios/sweep/report_html.hpp"

namespace mite::scenarios {
namespace {

// SIGINT, SIGTERM and SIGHUP stop `mite run` and `mite train` between events (or batches):
// nothing is written, and the exit code is 128 + the signal's number, as if the signal had
// ended the process (docs/RELIABILITY.md "Interruption").
std::atomic<bool> g_interrupt{false};
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal_number) {
  g_stop_signal = signal_number;
  g_interrupt.store(true);
}
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

void catch_stop_signals() {
  struct sigaction action {};
  sigemptyset(&action.sa_mask);
  action.sa_handler = on_stop_signal;
  for (int s : kStopSignals) ::sigaction(s, &action, nullptr);
}

// The exit code and the message's tail for a run or training that stopped on a signal.
int interrupted_exit_code() { return g_stop_signal ? 128 + g_stop_signal : kExitInterrupted; }
const char* stop_signal_name() {
  switch (g_stop_signal) {
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "SIGINT";
  }
}

struct ScenarioArgs {
  std::string path;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
};

void add_scenario_options(CLI::App* cmd, ScenarioArgs& args) {
  cmd->add_option("SCENARIO", args.path, "Scenario JSON file (see docs/SCENARIOS.md)")->required();
  cmd->add_option("--set", args.sets,
                  "Override one value before validation: /json/pointer=value (repeatable), "
                  "e.g. --set /robots/0/mass_kg=0.5 --set /name=trial")
      ->type_name("PTR=VALUE");
}

ScenarioConfig load(const ScenarioArgs& args) {
  LoadOptions options;
  std::vector<std::string> problems;
  for (const auto& s : args.sets) {
    try {
      options.overrides.push_back(parse_override(s));
    } catch (const InputError& e) {
      for (const auto& p : e.problems()) problems.push_back(p);
    }
  }
  if (!problems.empty()) throw InputError(problems);
  options.seed = args.seed;
  return load_scenario_file(args.path, options);
}

// A trace hash as `mite run` prints it and tests/golden/ holds it: 16 hex digits, in lower case.
std::string expected_trace_hash(const std::string& text) {
  std::string hash;
  for (char c : text)
    if (std::isxdigit(static_cast<unsigned char>(c))) hash += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (hash.size() != 16 || text.size() != 16)
    throw InputError({"--expect-hash " + text + ": expected a trace hash of 16 hex digits (as `mite run` prints it, e.g. e529b832c1fb62f0)"});
  return hash;
}

void print_problems(const InputError& e) {
  const auto& problems = e.problems();
  std::fprintf(stderr, "mite: invalid input (%zu problem%s):\n", problems.size(), problems.size() == 1 ? "" : "s");
  for (const auto& p : problems) std::fprintf(stderr, "  %s\n", sim::printable(p, sim::LineBreaks::keep).c_str());
}

// A run writes only into its own output directory: an empty or missing one (mite's temporary
// files aside, scenarios/output_dir.hpp), or one that holds an earlier run of the same scenario,
// whose files the run then replaces. Anything else needs --force.
void refuse_foreign_output_dir(const std::string& dir, const std::string& scenario) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError({"--out " + dir + ": exists and is not a directory"});
  std::string first_file;  // the first entry that is not one of mite's temporary names
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!temp_name_pid(name) && (first_file.empty() || name < first_file)) first_file = name;
  }
  if (first_file.empty()) return;
  const fs::path report = fs::path(dir) / "report.json";
  std::string owner;
  if (fs::is_regular_file(report, ec)) {
    std::ifstream in(report);
    try {
      owner = nlohmann::json::parse(in).at("scenario").at("name").get<std::string>();
    } catch (const std::exception&) {
    }
  }
  if (owner == scenario) return;
  const std::string quoted_file = nlohmann::json(first_file).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  throw InputError({"--out " + dir + ": " +
                    (owner.empty() ? "holds files that are not a mite run's output (" + quoted_file + ")"
                                   : "holds the output of scenario \"" + owner + "\"") +
                    "; choose another directory or pass --force"});
}

void print_summary(const RunResult& result) {
  const auto& r = result.report;
  std::printf("scenario   %s (sha256 %s...)\n", r["scenario"]["name"].get<std::string>().c_str(),
              r["scenario"]["sha256"].get<std::string>().substr(0, 12).c_str());
  std::printf("simulated  %.3f s in %.3f s wall (%s real time), %llu events\n", r["sim_time_s"].get<double>(),
              r["wall_time_s"].get<double>(), realtime_factor_text(r["realtime_factor"].get<double>()).c_str(),
              static_cast<unsigned long long>(r["events"].get<std::uint64_t>()));
  std::printf("trace hash %s\n", r["trace_hash"].get<std::string>().c_str());
  const bool shared_channel = r["base_station"].contains("channel") && !r["base_station"]["channel"].is_null();
  for (const auto& robot : r["robots"]) {
    const auto& p = robot["final"]["position_m"];
    std::printf("robot %-8s %-6s final position (%.4f, %.4f, %.4f) m\n", robot["name"].get<std::string>().c_str(),
                robot["kind"].get<std::string>().c_str(), p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    const auto count = [](const auto& object, const char* key) { return static_cast<long long>(object[key].template get<std::int64_t>()); };
    for (const auto& n : robot["navigation"])
      if (n.contains("errors"))
        std::printf("  where it went: %s (%s) over %.2f m, %lld frames (%lld poses delivered, %lld lost): mean error %.3f m, ATE %.3f m\n",
                    n["task"].get<std::string>().c_str(), n["detector"].get<std::string>().c_str(), n["path_length_m"].get<double>(),
                    count(n, "frames"), count(n, "poses_delivered"), count(n, "poses_lost"), n["errors"]["mean_euclidean_m"].get<double>(),
                    n["ate"]["rmse_m"].get<double>());
    for (const auto& c : robot["classification"])
      std::printf("  what it saw:   %s: %.1f %% correct on %lld answers delivered (%lld frames with a card, %lld lost)\n",
                  c["task"].get<std::string>().c_str(), 100.0 * c["accuracy"].get<double>(), count(c, "frames_classified"),
                  count(c, "frames_with_card"), count(c, "frames_lost"));
    const auto& e = robot["energy"];
    std::printf("  what it cost:  %.6g J (compute %.3g, sensing %.3g, radio %.3g, actuation %.3g, idle %.3g)\n", e["total_j"].get<double>(),
                e["by_category"]["compute"].get<double>(), e["by_category"]["sensing"].get<double>(),
                e["by_category"]["radio"].get<double>(), e["by_category"]["actuation"].get<double>(),
                e["by_category"]["idle"].get<double>());
    if (!robot["battery"].is_null()) {
      const auto& b = robot["battery"];
      if (b["depleted_at_s"].is_null())
        std::printf("  battery:       %.6g of %.6g J left\n", b["remaining_j"].get<double>(), b["capacity_j"].get<double>());
      else
        std::printf("  battery:       empty at %.6f s\n", b["depleted_at_s"].get<double>());
    }
    for (const auto& t : robot["tasks"]) {
      std::printf("  task %-10s %-8s %lld runs (%lld delivered, %lld lost): paid %.4g J; all on board %.4g J, "
                  "all offloaded %.4g J; delivered in %.4g s mean, %.4g s max",
                  t["name"].get<std::string>().c_str(), t["placement"].get<std::string>().c_str(), count(t, "invocations"),
                  count(t, "delivered"), count(t, "lost"), t["energy_j"]["actual"].get<double>(), t["energy_j"]["onboard"].get<double>(),
                  t["energy_j"]["offload"].get<double>(), t["latency_s"]["mean"].get<double>(), t["latency_s"]["max"].get<double>());
      if (shared_channel) std::printf(" (queued %.4g s)", t["queue_wait_s"]["mean"].get<double>());
      std::printf("\n");
    }
  }
  if (shared_channel) {
    const auto& c = r["base_station"]["channel"];
    std::printf("channel    shared: %lld transfers, busy %.4g s (%.1f %% of the run), wait per transfer mean %.4g s, max %.4g s\n",
                static_cast<long long>(c["transfers"].get<std::int64_t>()), c["busy_s"].get<double>(),
                100.0 * c["utilisation"].get<double>(), c["queue_wait_s"]["mean"].get<double>(),
                c["queue_wait_s"]["max"].get<double>());
  }
  std::printf("report     %s\n", result.report_path.c_str());
  std::printf("html      %s\n", (std::filesystem::path(result.report_path).parent_path() / "report.html").c_str());
  if (!result.trace_path.empty()) std::printf("trace      %s\n", result.trace_path.c_str());
}

}  // namespace

int run_cli(int argc, char** argv) {
  // mite reports file problems itself, naming the JSON path; OpenCV's own warnings would only
  // repeat them on stderr in another format.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"mite: a deterministic discrete-event simulator of millimetre-scale robots with energy accounting.\n"
               "Runs JSON scenarios headless and writes a report (report.json) per run.\n"
               "Exit codes: 0 ok, 1 other error, 2 bad input, 3 simulation failure, 4 results differ from\n"
               "--expect-hash (run) or --expect-results (sweep); `run`, `train` and `sweep` stopped by SIGINT,\n"
               "SIGTERM or SIGHUP write nothing more and exit 130, 143 or 129 (128 + the signal).",
               "mite"};
  app.set_version_flag("--version", std::string("mite ") + build_info::version + " (" + build_info::build_type + ", " +
                                        build_info::compiler + ")");
  app.require_subcommand(1);
  app.footer("Run `mite COMMAND --help` for a command's options. Scenario keys: docs/SCENARIOS.md.\n");

  ScenarioArgs run_args;
  std::string out_dir;
  bool trace = false;
  auto* run = app.add_subcommand("run", "Run a scenario and write its report");
  add_scenario_options(run, run_args);
  run->add_option("--out", out_dir, "Output directory (default: the scenario's /outputs/dir, else out/NAME)");
  add_seed_option(run, run_args.seed, "Replace the scenario's /seed (an integer in [0, 2^64 - 1])");
  bool force = false;
  run->add_flag("--force", force,
                "Write into an output directory that holds another scenario's results or other files (mite's own output "
                "files there are replaced, other files are left)");
  run->add_flag("--trace", trace, "Also write trace.jsonl (every recorded event, one JSON object a line)");
  bool run_quiet = false;
  run->add_flag("--quiet", run_quiet, "No progress line on stderr (it appears only on a terminal anyway)");
  bool profile = false;
  run->add_flag("--profile", profile,
                "Time each stage of the run (setup, physics, camera, visual odometry, label pass, classifier) by the "
                "wall clock: a table after the summary and \"profile\" in report.json; the results do not change");
  std::optional<std::string> expect_hash;
  run->add_option("--expect-hash", expect_hash,
                  "After the run (outputs written as usual), exit 4 unless its trace hash is HEX, the 16 hex digits "
                  "`mite run` prints, e.g. from tests/golden/ (docs/DETERMINISM.md)")
      ->type_name("HEX");
  std::optional<int> frames;
  run->add_option("--frames", frames, "Write the first N frames of every camera as PNG to OUT/frames/ROBOT/")
      ->check(CLI::Range(0, 100000));

  ScenarioArgs render_args;
  double render_at_s = 0.0;
  std::string render_out, render_robot;
  auto* render_cmd = app.add_subcommand("render", "Render one camera frame at a given time, with and without noise");
  add_scenario_options(render_cmd, render_args);
  render_cmd->add_option("--at", render_at_s, "Simulated time of the frame, in seconds")->required()->check(CLI::NonNegativeNumber);
  render_cmd->add_option("--out", render_out, "PNG file for the noisy frame; the noise-free one goes beside it as NAME-clean.png")
      ->required();
  render_cmd->add_option("--robot", render_robot, "Robot whose camera renders (default: the first robot with a camera)");
  add_seed_option(render_cmd, render_args.seed, "Replace the scenario's /seed (an integer in [0, 2^64 - 1])");

  ScenarioArgs validate_args;
  auto* validate = app.add_subcommand("validate", "Check a scenario without running it; lists every problem");
  add_scenario_options(validate, validate_args);

  // Command modules (scenarios/<module>/) register their subcommands here, one line each.
  std::vector<RegisteredCommand> modules;
  for (auto& c : add_learn_commands(app)) modules.push_back(c);
  for (auto& c : add_kitti_vo_commands(app)) modules.push_back(c);
  for (auto& c : add_sweep_commands(app, {learn_command_for_sweeps(), kitti_vo_command_for_sweeps()})) modules.push_back(c);

  bool models_json = false;
  auto* models = app.add_subcommand("models", "List the classifier zoo: parameters, true MACs, element-wise ops, "
                                              "paper-convention MACs and activation memory");
  models->add_flag("--json", models_json, "Print the table as JSON");

  std::string train_config;
  auto* train = app.add_subcommand("train", "Train a classifier from a config (model, dataset, schedule, augmentation, seed; "
                                            "writes weights.safetensors, training.csv and report.json), or a Leaky-SLIPD "
                                            "mask from a config with \"kind\": \"slipd\" (writes mask.txt; docs/MODELS.md)");
  train->add_option("CONFIG", train_config, "Training config JSON, e.g. models/microbotnet-x032-fashion-mnist.json")->required();
  bool train_quiet = false;
  train->add_flag("--quiet", train_quiet, "No progress: neither the live line (on a terminal) nor the periodic batch lines");

  std::string eval_weights, eval_dataset = "fashion-mnist", eval_directory;
  bool eval_json = false, eval_int8 = false;
  std::int64_t eval_limit = 0;
  auto* eval = app.add_subcommand("eval", "Top-1 and per-class accuracy of trained weights on a dataset's test split");
  eval->add_option("WEIGHTS", eval_weights, "weights.safetensors written by mite train")->required();
  eval->add_option("--dataset", eval_dataset, "fashion-mnist (Debian's copy) or cifar10")
      ->check(CLI::IsMember({"fashion-mnist", "cifar10"}));
  eval->add_option("--directory", eval_directory, "Dataset folder (required for cifar10: its .bin files)");
  eval->add_option("--limit", eval_limit, "Evaluate only the first N test images")->check(CLI::NonNegativeNumber);
  eval->add_flag("--int8", eval_int8, "Also quantise to int8 (calibrated on 512 training images) and report both accuracies");
  eval->add_flag("--json", eval_json, "Print JSON");
  std::string eval_input;
  eval->add_option("--input", eval_input,
                   "Instead of a dataset's accuracy, the logits and argmax of every image in a float32 .npy array "
                   "(N, C, H, W), preprocessed only as the weights' metadata says (docs/MODELS.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    for (const auto& m : modules)
      if (*m.command) return m.run();
    if (*validate) {
      const ScenarioConfig config = load(validate_args);
      std::printf("%s: ok (scenario \"%s\", %zu robot%s, %.3f s, sha256 %s)\n", validate_args.path.c_str(),
                  config.name.c_str(), config.robots.size(), config.robots.size() == 1 ? "" : "s",
                  sim::to_seconds(config.duration), config.sha256.c_str());
      return kExitOk;
    }
    if (*train) {
      // A missing file, a directory, /dev/zero: refused by the bounded reader, by name.
      if (is_slipd_train_config(train_config)) return run_slipd_train_command(train_config, std::cerr);
      classify::TrainJob job;
      try {
        job = classify::read_train_job(train_config);
      } catch (const std::invalid_argument& e) {
        throw InputError({e.what()});  // read_train_job names the file
      }
      if (train_quiet) job.progress_every = 0;
      job.interrupt = &g_interrupt;
      catch_stop_signals();
      StatusLine line(train_quiet);
      classify::TrainProgress on_batch;
      if (line.shown())
        on_batch = [&](const classify::EpochReport& r, std::int64_t batch, std::int64_t batches) {
          if (batch == batches) {  // the epoch's line stays
            line.clear();
            std::fprintf(stderr, "epoch %lld/%lld: loss %.4f, train accuracy %.2f %%, %.0f images/s\n",
                         static_cast<long long>(r.epoch), static_cast<long long>(job.training.epochs), r.loss,
                         100.0 * r.accuracy, r.images_per_second);
            return;
          }
          if (!line.due()) return;
          line.show(training_progress_text(r, batch, batches, job.training.epochs, job.training.batch_size));
        };
      const auto outcome = classify::run_train_job(job, std::cerr, on_batch);
      line.clear();
      write_training_plot(job.output_directory);
      std::fprintf(stderr, "wrote weights.safetensors (test top-1 %.2f %%), training.csv, training.png and report.json to %s\n",
                   100.0 * outcome.test.top1, job.output_directory.c_str());
      return kExitOk;
    }
    if (*eval) {
      classify::DatasetChoice dataset;
      dataset.name = eval_dataset;
      dataset.directory = eval_directory;
      dataset.test_limit = eval_limit;
      nlohmann::json result;
      try {
        if (!eval_input.empty()) {
          result = classify::evaluate_array(eval_weights, eval_input);
          std::printf("%s", eval_json ? (result.dump(2) + "\n").c_str() : classify::array_evaluation_text(result).c_str());
          return kExitOk;
        }
        result = eval_int8 ? classify::evaluate_int8(eval_weights, dataset) : classify::evaluate_classifier(eval_weights, dataset);
      } catch (const std::invalid_argument& e) {
        throw InputError({e.what()});
      }
      if (eval_json || eval_int8)
        std::printf("%s\n", result.dump(2).c_str());
      else
        std::printf("%s", classify::evaluation_text(result).c_str());
      return kExitOk;
    }
    if (*models) {
      if (models_json)
        std::printf("%s\n", classify::model_table_json().dump(2).c_str());
      else
        std::printf("%s", classify::model_table_text().c_str());
      return kExitOk;
    }
    if (*render_cmd) {
      ScenarioConfig config = load(render_args);
      const sim::Time at = sim::from_seconds(render_at_s);
      if (at > config.duration)
        throw InputError({"--at " + std::to_string(render_at_s) + ": after the scenario's end (/duration_s = " +
                          std::to_string(sim::to_seconds(config.duration)) + ")"});
      if (render_out.size() < 5 || render_out.substr(render_out.size() - 4) != ".png")
        throw InputError({"--out " + render_out + ": expected a file name ending in .png"});
      RunOptions options;
      options.snapshot = SnapshotRequest{at, render_robot, render_out};
      const RunResult result = run_scenario(config, options);
      for (const auto& f : result.snapshot_files) std::printf("wrote %s\n", f.c_str());
      return kExitOk;
    }
    if (*run) {
      const std::string expected_hash = expect_hash ? expected_trace_hash(*expect_hash) : "";
      ScenarioConfig config = load(run_args);
      if (frames) config.outputs.frames = *frames;
      RunOptions options;
      options.out_dir = out_dir.empty() ? config.outputs.dir : out_dir;
      if (!force) refuse_foreign_output_dir(options.out_dir, config.name);
      options.write_trace = trace || config.outputs.trace;
      options.profile = profile;
      options.interrupt = &g_interrupt;
      options.before_commit = [](const std::string& staged_dir) { write_report_html(staged_dir); };
      catch_stop_signals();
      StatusLine progress(run_quiet);
      if (progress.shown())
        options.on_progress = [&progress](sim::Time now, sim::Time end) {
          if (progress.due())
            progress.show(simulation_progress_text(sim::to_seconds(now), sim::to_seconds(end), progress.elapsed_s()));
        };
      const RunResult result = run_scenario(config, options);
      progress.clear();
      print_summary(result);
      if (result.report.contains("profile")) std::printf("%s", profile_text(result.report["profile"]).c_str());
      if (!expected_hash.empty()) {
        const std::string hash = result.report["trace_hash"].get<std::string>();
        if (hash != expected_hash) {
          std::fprintf(stderr, "mite: trace hash %s differs from --expect-hash %s (the outputs are written)\n", hash.c_str(),
                       expected_hash.c_str());
          return kExitResultsDiffer;
        }
        std::printf("expected   trace hash matches --expect-hash\n");
      }
      return kExitOk;
    }
  } catch (const InputError& e) {
    print_problems(e);
    return kExitBadInput;
  } catch (const sim::BadInputFile& e) {  // a weights, dataset or other input file refused outside a scenario
    print_problems(InputError({e.what()}));
    return kExitBadInput;
  } catch (const SimulationFailure& e) {
    std::fprintf(stderr, "mite: simulation failed: %s\n", sim::printable(e.what(), sim::LineBreaks::keep).c_str());
    return kExitSimulationFailure;
  } catch (const sim::NumericDivergence& e) {  // outside a run: NaN weights in `mite eval`, a diverged `mite train`
    std::fprintf(stderr, "mite: numeric failure: %s\n", sim::printable(e.what(), sim::LineBreaks::keep).c_str());
    return kExitSimulationFailure;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "mite: %s (%s)\n", e.what(), stop_signal_name());
    return interrupted_exit_code();
  } catch (const classify::TrainingInterrupted& e) {
    std::fprintf(stderr, "mite: %s (%s)\n", e.what(), stop_signal_name());
    return interrupted_exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mite: error: %s\n", sim::printable(e.what(), sim::LineBreaks::keep).c_str());
    return kExitError;
  }
  return kExitError;
}

}  // namespace mite::scenarios
