#pragma once
// Reading the JSON documents of this module (learn scenarios, filter-study experiments) the way
// run scenarios are read: bounded file size, malformed JSON reported with line and column (by
// the run-scenario loader, so the messages match), and `--set /pointer=value` overrides.
#include <string>
#include <vector>

#include "scenarios/config/json_reader.hpp"
#include "scenarios/config/load.hpp"

namespace mite::scenarios {

// The whole file. Throws InputError (missing, a directory, too big, unreadable, empty).
std::string read_document_file(const std::string& path);

// The parsed top-level object. Throws InputError naming the position of a JSON error.
Json parse_document(const std::string& text, const std::string& source);

// Sets the value at o.pointer, creating missing objects on the way; a pointer that cannot be
// set is a problem naming the --set argument.
void apply_pointer_override(Json& doc, const Override& o, std::vector<std::string>& problems);

}  // namespace mite::scenarios
