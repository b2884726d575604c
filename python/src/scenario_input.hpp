#pragma once
// What the Python module is given for a scenario: a file (read and validated as `mite run`
// reads it) or the text of a dict the user built, with --seed and --set, loaded by the same
// scenarios::load_scenario_* functions the CLI uses.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenarios/config/config.hpp"

namespace mite::python {

struct ScenarioInput {
  std::string path;    // a scenario file, or empty: `text` is the scenario
  std::string text;    // the scenario as JSON text (a dict the user passed)
  std::string source;  // names `text` in messages; its folder resolves relative paths ("" : the current one)
  std::optional<std::uint64_t> seed;                     // replaces /seed, like --seed
  std::vector<std::pair<std::string, std::string>> sets;  // (JSON pointer, value as JSON text), like --set
};

// Loads and validates. Throws scenarios::InputError listing every problem.
scenarios::ScenarioConfig load_config(const ScenarioInput& input);

// ODE's collision and random state and the OSMesa context are the process's own: whatever runs,
// steps or renders holds this lock (the GIL is released meanwhile, so other Python threads go on).
std::mutex& engine_mutex();

}  // namespace mite::python
