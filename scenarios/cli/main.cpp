#include "scenarios/cli/cli.hpp"

int main(int argc, char** argv) { return mite::scenarios::run_cli(argc, argv); }
