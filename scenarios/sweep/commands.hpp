#pragma once
// The `mite sweep` and `mite report` subcommands (registered by cli.cpp), and the report page
// `mite run` writes beside report.json.
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"
#include "scenarios/report/report_html.hpp"

namespace mite::scenarios {

// `sweepable` lists the commands a sweep file's /command may name besides `run`.
std::vector<RegisteredCommand> add_sweep_commands(CLI::App& app, std::vector<SweepableCommand> sweepable = {});

}  // namespace mite::scenarios
