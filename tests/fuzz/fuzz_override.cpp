// Fuzz target: `--set` arguments. Each line of the input is one argument to parse_override;
// the overrides that parse are applied to a fixed valid scenario through load_scenario_text.
// Properties: parse_override and the load either succeed or throw InputError (nothing else);
// an accepted result reloads from its canonical document to the same hash.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "scenarios/config/load.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using mite::fuzz::require;
using mite::scenarios::InputError;
using mite::scenarios::LoadOptions;

namespace {

// Every kind of robot and most objects, so pointers have something to land on.
constexpr std::string_view kBaseScenario = R"({
  "name": "override_base", "seed": 1, "duration_s": 1.0,
  "physics": { "dt_s": 0.001, "gravity_m_s2": [0, 0, -9.81], "solver_iterations": 50 },
  "world": {
    "ground": { "surface": { "friction": 0.5 }, "appearance": { "texture": "checker" } },
    "obstacles": [ { "name": "crate", "shape": { "kind": "box", "size_m": [0.3, 0.3, 0.3] }, "position_m": [1, 0, 0.15] } ]
  },
  "robots": [
    { "name": "block", "kind": "body", "shape": { "kind": "box", "size_m": [0.1, 0.1, 0.05] }, "mass_kg": 0.2,
      "position_m": [0, 0, 0.025], "battery": { "capacity_j": 1 },
      "tasks": [ { "name": "work", "kind": "workload", "period_s": 0.5, "macs": 1000, "placement": "adaptive" } ] },
    { "name": "rig", "kind": "rig",
      "waypoints": [ { "t_s": 0, "position_m": [0, 0, 0.06] }, { "t_s": 1, "position_m": [1, 0, 0.06] } ],
      "camera": { "rate_hz": 10, "width": 16, "height": 16, "noise": { "gaussian_sigma": 2 } } },
    { "name": "flyer", "kind": "quadrotor", "command": { "mode": "position", "position_m": [0, 0, 1] } },
    { "name": "hexapod", "kind": "walker" }
  ],
  "outputs": { "energy_interval_s": 0.5 }
})";

constexpr std::size_t kMaxOverrides = 16;

// Overrides are only worth fuzzing against a scenario that loads without them.
void require_base_scenario_loads() {
  static const bool loads = [] {
    try {
      mite::scenarios::load_scenario_text(std::string(kBaseScenario), "override_base.json");
      return true;
    } catch (const InputError& e) {
      std::fprintf(stderr, "override_base.json: %s\n", e.what());
      return false;
    }
  }();
  require(loads, "the base scenario is valid");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  require_base_scenario_loads();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  LoadOptions options;
  std::size_t begin = 0;
  while (begin <= input.size() && options.overrides.size() < kMaxOverrides) {
    std::size_t end = input.find('\n', begin);
    if (end == std::string_view::npos) end = input.size();
    const std::string argument(input.substr(begin, end - begin));
    try {
      options.overrides.push_back(mite::scenarios::parse_override(argument));
      require(!options.overrides.back().pointer.empty() && options.overrides.back().pointer[0] == '/',
              "an accepted override's pointer starts with /");
    } catch (const InputError& e) {
      require(!e.problems().empty(), "a refused override names its problem");
    } catch (const nlohmann::json::exception& e) {
      if (!mite::fuzz::is_known_open_bug(e)) throw;
    }
    begin = end + 1;
  }
  try {
    const auto config = mite::scenarios::load_scenario_text(std::string(kBaseScenario), "override_base.json", options);
    const auto again = mite::scenarios::load_scenario_text(config.document.dump(), "override_base.json");
    require(again.sha256 == config.sha256, "an overridden scenario's document reloads to the same hash");
  } catch (const nlohmann::json::exception& e) {
    if (!mite::fuzz::is_known_open_bug(e)) throw;
  } catch (const InputError& e) {
    require(!e.problems().empty(), "InputError carries at least one problem");
  }
  return 0;
}
