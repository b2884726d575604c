#pragma once
// The learning command module: `mite learn SCENARIO` (the walker learns a gait, Algorithm 1 or
// the random-search baseline) and `mite filter-study EXPERIMENT` (the paper's data-filtering
// experiment on simulated quadrotor transitions). Registered in scenarios/cli/cli.cpp.
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

std::vector<RegisteredCommand> add_learn_commands(CLI::App& app);

// `mite learn` as the runs of a sweep (a sweep file with "command": "learn"): metrics come from
// learn_report.json.
SweepableCommand learn_command_for_sweeps();

}  // namespace mite::scenarios
