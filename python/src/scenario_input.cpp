#include "scenario_input.hpp"

#include "scenarios/config/load.hpp"

namespace mite::python {

scenarios::ScenarioConfig load_config(const ScenarioInput& input) {
  scenarios::LoadOptions options;
  options.seed = input.seed;
  // Each (pointer, value) is the CLI's `--set POINTER=VALUE`, parsed and refused alike.
  std::vector<std::string> problems;
  for (const auto& [pointer, value] : input.sets) {
    try {
      options.overrides.push_back(scenarios::parse_override(pointer + "=" + value));
    } catch (const scenarios::InputError& e) {
      for (const auto& p : e.problems()) problems.push_back(p);
    }
  }
  if (!problems.empty()) throw scenarios::InputError(problems);
  if (!input.path.empty()) return scenarios::load_scenario_file(input.path, options);
  return scenarios::load_scenario_text(input.text, input.source, options);
}

std::mutex& engine_mutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace mite::python
