#pragma once
// Files a scenario names (textures, card images, classifier weights, Leaky-SLIPD masks):
// relative paths are read from the scenario file's folder, and a missing file is reported with
// the path it resolved to, so a user sees where mite looked.
#include <string>

#include "scenarios/json_reader.hpp"

namespace mite::scenarios {

// `file` as given, or resolved against `base_dir` (the scenario file's folder) when relative.
std::string resolve_input_path(const std::string& base_dir, const std::string& file);

// True when `resolved` exists. Otherwise adds, under `json_path`, "no such file: GIVEN
// (resolved against the scenario's folder to ABSOLUTE)" and returns false.
bool input_file_exists(Problems& problems, const std::string& json_path, const std::string& given, const std::string& resolved);

}  // namespace mite::scenarios
