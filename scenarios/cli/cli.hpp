#pragma once
// The `mite` command line: every command module's subcommands on one app, and one mapping of
// errors to exit codes (cli/exit_codes.hpp).
#include "scenarios/cli/exit_codes.hpp"

namespace mite::scenarios {

int run_cli(int argc, char** argv);

}  // namespace mite::scenarios
