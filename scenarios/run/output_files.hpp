#pragma once
// Output files are written whole or not at all, and never through a link planted where they go:
// sim/output_file.hpp creates every file new and renames a finished one onto its final name.
// The names here are those of sim/, for the scenarios' code that has always called them so.
#include <string>

#include "sim/output_file.hpp"

namespace mite::scenarios {

using sim::commit_file;
using sim::temp_name_for;
using sim::write_file_atomic;

// Whether `name` (a scenario's, robot's or task's) can be one component of an output path:
// non-empty, no '/' or '\\', no NUL, and not "." or "..", which would leave the directory.
bool usable_in_file_names(const std::string& name);
// The message for a name that is not: "expected a non-empty name without path separators
// (and not \".\" or \"..\"), got \"NAME\"".
std::string file_name_problem(const std::string& name);

}  // namespace mite::scenarios
