#pragma once
// The trainers' commands: `mite train CONFIG` (a classifier, autonomy/classify's trainer; or a
// Leaky-SLIPD mask, train/slipd_train.hpp, when the config says "kind": "slipd"), `mite eval
// WEIGHTS` and `mite models` (the classifier zoo).
#include <vector>

#include <CLI/CLI.hpp>

#include "scenarios/cli/command.hpp"

namespace mite::scenarios {

std::vector<RegisteredCommand> add_trainer_commands(CLI::App& app);

}  // namespace mite::scenarios
