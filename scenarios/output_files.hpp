#pragma once
// Output files are written whole or not at all: content goes to a temporary file in the same
// directory, which is renamed over the final name (rename is atomic within a file system).
#include <string>

namespace mite::scenarios {

void write_file_atomic(const std::string& path, const std::string& content);
// Renames a finished temporary file onto `path`.
void commit_file(const std::string& temp_path, const std::string& path);
// The temporary name used for `path`.
std::string temp_name_for(const std::string& path);

// Whether `name` (a scenario's, robot's or task's) can be one component of an output path:
// non-empty, no '/' or '\\', no NUL, and not "." or "..", which would leave the directory.
bool usable_in_file_names(const std::string& name);
// The message for a name that is not: "expected a non-empty name without path separators
// (and not \".\" or \"..\"), got \"NAME\"".
std::string file_name_problem(const std::string& name);

}  // namespace mite::scenarios
