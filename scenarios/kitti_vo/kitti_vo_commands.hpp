#pragma once
// `mite vo CONFIG.json`: visual odometry on a KITTI odometry sequence (kitti_vo_config.hpp),
// writing OUT/vo_report.json, OUT/trajectory.csv and OUT/results/00.txt (the estimate in
// KITTI's pose format). Sweepable: `"command": "vo"` in a sweep file.
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

std::vector<RegisteredCommand> add_kitti_vo_commands(CLI::App& app);
SweepableCommand kitti_vo_command_for_sweeps();

}  // namespace mite::scenarios
