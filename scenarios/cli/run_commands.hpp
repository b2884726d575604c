#pragma once
// `mite run`, `mite render` and `mite validate`: a scenario loaded with its --set overrides
// and --seed, then run (report.json, report.html, the summary), rendered at one time, or only
// checked.
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

std::vector<RegisteredCommand> add_run_commands(CLI::App& app);

}  // namespace mite::scenarios
