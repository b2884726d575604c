#pragma once
// `mite filter-study EXPERIMENT.json [--out DIR] [--seed N] [--set ...]`: the paper's
// data-filtering experiment (paper-results.md section 1) on quadrotor transitions collected in
// the simulator. Writes filter_study.json, filter_study.csv and filter_study.svg.
#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

RegisteredCommand add_filter_study_command(CLI::App& app);

}  // namespace mite::scenarios
