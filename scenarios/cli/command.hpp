#pragma once
// How a command module (sweeps, reports, learning, ...) adds subcommands to the `mite` CLI: it
// registers them on the app and hands back what to run when one of them was given. The CLI
// maps exceptions to exit codes for every command alike (InputError -> 2, SimulationFailure -> 3).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/config/load.hpp"

namespace mite::scenarios {

struct RegisteredCommand {
  CLI::App* command;         // the subcommand registered on the app
  std::function<int()> run;  // runs it after parsing; returns the exit code
};

// A command whose runs a sweep can drive (`mite run` by default, `mite learn` from its module):
// each sweep run is `mite NAME SCENARIO --out DIR [extra_arguments] --seed S --set ...`.
struct SweepableCommand {
  std::string name;                          // the subcommand
  std::string report_file;                   // the JSON file in --out whose values are the metrics
  std::vector<std::string> extra_arguments;  // e.g. --force for `run` (the sweep owns the folder)
  struct Identity {
    std::string sha256;  // of the scenario as loaded
    std::uint64_t seed = 0;
  };
  // Loads the scenario with the overrides applied; throws InputError listing every problem.
  std::function<Identity(const std::string& path, const std::vector<Override>& overrides)> load;
};

}  // namespace mite::scenarios
