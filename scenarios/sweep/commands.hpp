#pragma once
// The `mite sweep` subcommand (registered by cli/cli.cpp).
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

// `sweepable` lists the commands a sweep file's /command may name besides `run`.
std::vector<RegisteredCommand> add_sweep_commands(CLI::App& app, std::vector<SweepableCommand> sweepable = {});

}  // namespace mite::scenarios
