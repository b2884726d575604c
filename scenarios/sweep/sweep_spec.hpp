#pragma once
// A sweep file (docs/SWEEPS.md): a base scenario, axes of --set overrides and seeds, and the
// report.json values to collect from every run. Reading it validates everything a sweep needs
// before anything runs, including every combination of axis values against the scenario.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

struct SweepAxis {
  std::string pointer;                  // the scenario value it sets, e.g. /robots/1/battery/capacity_j
  std::vector<nlohmann::json> values;   // in the order the file gives (or the range generates) them
};

struct SweepSpec {
  std::string name;           // /name, default: the sweep file's stem
  std::string source;         // the sweep file
  std::string scenario_path;  // /scenario, resolved against the sweep file's folder
  SweepableCommand command;   // /command: what each run is (`mite run` unless the file says)
  std::string scenario_sha256;  // of the base scenario as loaded (no overrides)
  std::vector<SweepAxis> axes;
  std::vector<std::uint64_t> seeds;  // every cell runs once per seed
  std::vector<std::string> metrics;  // report.json pointers collected from every run
};

// The largest sweep accepted, so a typo in a range cannot ask for a billion runs.
inline constexpr std::size_t kMaxSweepRuns = 100000;
inline constexpr std::size_t kMaxAxisValues = 10000;

// `mite run` as a sweep's runs: report.json, and --force (the sweep owns each run's folder).
SweepableCommand run_command_for_sweeps();

// Reads and validates `path`; `/command` names one of `commands` (`run` when absent). Throws
// InputError listing every problem by its JSON pointer.
SweepSpec read_sweep_file(const std::string& path, const std::vector<SweepableCommand>& commands = {run_command_for_sweeps()});

// A fingerprint of everything that decides the runs and their result lines; `--resume` refuses
// an output folder started by a different sweep.
std::string sweep_fingerprint(const SweepSpec& spec);

}  // namespace mite::scenarios
