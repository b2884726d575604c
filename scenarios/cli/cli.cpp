#include "scenarios/cli/cli.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "autonomy/classify/train_job.hpp"
#include "mite/build_info.hpp"
#include "scenarios/cli/command.hpp"
#include "scenarios/cli/run_commands.hpp"
#include "scenarios/cli/stop_signals.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/kitti_vo/kitti_vo_commands.hpp"
#include "scenarios/learn/learn_commands.hpp"
#include "scenarios/report/report_command.hpp"
#include "scenarios/run/runner.hpp"
#include "scenarios/sweep/commands.hpp"
#include "scenarios/train/classifier_commands.hpp"
#include "sim/bounded_file.hpp"
#include "sim/numeric_divergence.hpp"
#include "sim/printable.hpp"

namespace mite::scenarios {
namespace {

void print_problems(const InputError& e) {
  const auto& problems = e.problems();
  std::fprintf(stderr, "mite: invalid input (%zu problem%s):\n", problems.size(), problems.size() == 1 ? "" : "s");
  for (const auto& p : problems) std::fprintf(stderr, "  %s\n", sim::printable(p, sim::LineBreaks::keep).c_str());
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

  // Every command, from its module (cli/run_commands, learn/, kitti_vo/, sweep/, report/, train/), one
  // line each; the order is the one `mite --help` lists them in.
  std::vector<RegisteredCommand> commands;
  for (auto& c : add_run_commands(app)) commands.push_back(c);
  for (auto& c : add_learn_commands(app)) commands.push_back(c);
  for (auto& c : add_kitti_vo_commands(app)) commands.push_back(c);
  for (auto& c : add_sweep_commands(app, {learn_command_for_sweeps(), kitti_vo_command_for_sweeps()})) commands.push_back(c);
  for (auto& c : add_report_command(app)) commands.push_back(c);
  for (auto& c : add_trainer_commands(app)) commands.push_back(c);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    for (const auto& c : commands)
      if (*c.command) return c.run();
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
