#include "scenarios/sweep/commands.hpp"

#include <memory>
#include <thread>

#include "scenarios/sweep/sweep_runner.hpp"
#include "scenarios/sweep/sweep_spec.hpp"

namespace mite::scenarios {
namespace {

struct SweepArgs {
  std::string path;
  std::string out_dir;
  std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
  bool resume = false;
  bool quiet = false;
  std::string expect_results;
};

}  // namespace

std::vector<RegisteredCommand> add_sweep_commands(CLI::App& app, std::vector<SweepableCommand> sweepable) {
  sweepable.insert(sweepable.begin(), run_command_for_sweeps());
  auto sweep_args = std::make_shared<SweepArgs>();
  auto* sweep = app.add_subcommand("sweep", "Run a scenario over axes of --set overrides and seeds; aggregate the results");
  sweep->description(
      "Run a scenario over axes of --set overrides and seeds (the cartesian product) and aggregate the results.\n"
      "Each run is a separate `mite run` process (or `mite learn`, by the file's /command) writing OUT/runs/RUN_ID/;\n"
      "each finished run appends one line to OUT/results.jsonl. At the end: OUT/summary.json, summary.csv and\n"
      "summary.html (mean, std, stderr per cell). An interrupted sweep keeps every finished run; --resume runs\n"
      "only the missing ones. Results are identical for any -j. Sweep file keys: docs/SWEEPS.md.");
  sweep->add_option("SWEEP", sweep_args->path, "Sweep JSON file (docs/SWEEPS.md)")->required();
  sweep->add_option("--out", sweep_args->out_dir, "Output directory (default: out/NAME, NAME the sweep's /name)");
  sweep->add_option("-j,--jobs", sweep_args->jobs, "Runs at a time, each its own process (default: the number of CPUs)")
      ->check(CLI::Range(1, 1024));
  sweep->add_flag("--resume", sweep_args->resume, "Finish a sweep started in --out: run only what results.jsonl lacks");
  sweep->add_flag("--quiet", sweep_args->quiet, "No progress line on stderr (it appears only on a terminal anyway)");
  sweep->add_option("--expect-results", sweep_args->expect_results,
                    "A results.jsonl recorded earlier: after the sweep, exit 4 (listing the runs that differ) unless every "
                    "result line equals it (docs/DETERMINISM.md)")
      ->type_name("FILE");

  return {
      {sweep,
       [sweep_args, sweepable] {
         const SweepSpec spec = read_sweep_file(sweep_args->path, sweepable);
         return run_sweep(spec, SweepOptions{sweep_args->out_dir, sweep_args->jobs, sweep_args->resume, sweep_args->quiet, sweep_args->expect_results});
       }},
  };
}

}  // namespace mite::scenarios
