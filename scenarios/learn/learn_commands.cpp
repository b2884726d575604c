#include "scenarios/learn/learn_commands.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unistd.h>

#include "scenarios/cli/exit_codes.hpp"
#include "scenarios/learn/filter_study_command.hpp"
#include "scenarios/learn/learn_report.hpp"
#include "scenarios/learn/learn_run.hpp"
#include "scenarios/learn/learn_scenario.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/cli/seed_option.hpp"

namespace mite::scenarios {
namespace {

struct LearnArgs {
  std::string path;
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
};

bool stderr_is_terminal() { return isatty(fileno(stderr)) == 1; }

LearnProgress terminal_progress() {
  if (!stderr_is_terminal()) return {};
  return [](const std::string& line) { std::fprintf(stderr, "\r%s\033[K", line.c_str()); };
}

int run_learn(const LearnArgs& args) {
  const LearnScenario scenario = load_learn_scenario_file(args.path, args.sets, args.seed);
  const std::string out_dir = args.out_dir.empty() ? scenario.base.outputs.dir : args.out_dir;
  const auto started = std::chrono::steady_clock::now();
  const LearnProgress progress = terminal_progress();
  const LearnRunResult result = run_learning(scenario, progress);
  if (progress) std::fprintf(stderr, "\n");
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const fs::path dir(out_dir);
  write_file_atomic((dir / "learn_report.json").string(), learn_report_json(scenario, result, wall_s).dump(2) + "\n");
  write_file_atomic((dir / "learn.csv").string(), learn_csv(result));
  write_file_atomic((dir / "controller.json").string(), controller_json(scenario, result).dump(2) + "\n");
  if (!result.model.is_null()) write_file_atomic((dir / "model.json").string(), result.model.dump() + "\n");
  if (result.model_weights) {
    const auto bytes = nn::serialise_safetensors(*result.model_weights);
    write_file_atomic((dir / "model.safetensors").string(), std::string(bytes.begin(), bytes.end()));
  }

  std::printf("learn      %s (%s, %zu trials, %.1f s simulated in %.1f s wall)\n", scenario.base.name.c_str(),
              scenario.learn.method == LearnMethod::mbrl ? "mbrl" : "random search", result.trials.size(),
              sim::to_seconds(result.end_time), wall_s);
  std::printf("initial    %.4f m per %.3g s trial (the scenario's gait)\n", result.initial_gait_distance_m,
              sim::to_seconds(scenario.learn.trial));
  std::printf("best       %.4f m (trial %d)\n", result.best_distance_m, result.best_trial);
  std::printf("energy     %.6g J%s\n", static_cast<double>(result.account.ledger().total()) / 1e15,
              result.depleted_at_s ? " (battery depleted: learning stopped)" : "");
  std::printf("report     %s\n", (dir / "learn_report.json").string().c_str());
  return kExitOk;
}

}  // namespace

SweepableCommand learn_command_for_sweeps() {
  return {"learn", "learn_report.json", {}, [](const std::string& path, const std::vector<Override>& overrides) {
            std::vector<std::string> sets;
            for (const auto& o : overrides) sets.push_back(o.pointer + "=" + o.value.dump());
            const LearnScenario scenario = load_learn_scenario_file(path, sets, std::nullopt);
            return SweepableCommand::Identity{scenario.sha256, scenario.base.seed};
          }};
}

std::vector<RegisteredCommand> add_learn_commands(CLI::App& app) {
  auto args = std::make_shared<LearnArgs>();
  auto* learn = app.add_subcommand("learn", "Learn a walker gait in the simulator (model-based RL, paper Algorithm 1, "
                                            "or random search); writes learn_report.json, learn.csv, controller.json, "
                                            "model.json and, for an MLP ensemble, model.safetensors");
  learn->add_option("SCENARIO", args->path, "Learn scenario JSON file (see docs/LEARNING.md)")->required();
  learn->add_option("--out", args->out_dir, "Output directory (default: the scenario's /outputs/dir, else out/NAME)");
  add_seed_option(learn, args->seed, "Replace the scenario's /seed (an integer in [0, 2^64 - 1])");
  learn->add_option("--set", args->sets, "Override one value before validation: /json/pointer=value (repeatable), "
                                         "e.g. --set /learn/iterations=3")
      ->type_name("PTR=VALUE");
  std::vector<RegisteredCommand> commands;
  commands.push_back({learn, [args] { return run_learn(*args); }});
  commands.push_back(add_filter_study_command(app));
  return commands;
}

}  // namespace mite::scenarios
