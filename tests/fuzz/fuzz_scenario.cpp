// Fuzz target: a scenario file's text through JSON parsing and validation
// (scenarios::load_scenario_text). Properties: the loader either accepts or throws InputError
// with at least one non-empty problem (anything else escaping is a bug); an accepted scenario's
// canonical document loads again to the same scenario hash.
#include <cstdint>
#include <string>

#include "scenarios/config/load.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using mite::fuzz::require;
using mite::scenarios::InputError;
using mite::scenarios::load_scenario_text;

namespace {
// A source in a directory that does not exist: a relative texture_file resolves to nothing.
const std::string kSource = "/nonexistent-mite-fuzz/fuzz.json";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > mite::scenarios::kMaxScenarioBytes) return 0;  // load_scenario_file refuses these first
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto config = load_scenario_text(text, kSource);
    const auto again = load_scenario_text(config.document.dump(), kSource);
    require(again.sha256 == config.sha256, "an accepted scenario's document reloads to the same hash");
  } catch (const nlohmann::json::exception& e) {
    if (!mite::fuzz::is_known_open_bug(e)) throw;
  } catch (const InputError& e) {
    require(!e.problems().empty(), "InputError carries at least one problem");
    for (const auto& problem : e.problems()) require(!problem.empty(), "every problem has a message");
  }
  return 0;
}
