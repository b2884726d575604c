#pragma once
// `mite report DIR`: report.html of a `mite run` folder rebuilt from its report.json, CSVs and
// frames (report/report_html.hpp), or a `mite train` folder's training.png from its training.csv.
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

std::vector<RegisteredCommand> add_report_command(CLI::App& app);

}  // namespace mite::scenarios
