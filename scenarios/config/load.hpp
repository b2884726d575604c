#pragma once
// Scenario loading: file -> JSON -> overrides (--set, --seed) -> validated ScenarioConfig.
// Nothing runs and nothing is written unless this succeeds.
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/config/config.hpp"

namespace mite::scenarios {

// Bad input: every problem found, each naming a JSON pointer or file position. Exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// One `--set /json/pointer=value` override. The value is parsed as JSON; text that is not
// valid JSON is taken as a string, so `--set /name=demo` works without quotes.
struct Override {
  std::string pointer;
  nlohmann::json value;
};
// Parses "/pointer=value". Throws InputError naming the argument.
Override parse_override(const std::string& argument);

struct LoadOptions {
  std::vector<Override> overrides;
  std::optional<std::uint64_t> seed;  // --seed replaces /seed
  std::set<std::string>* key_patterns = nullptr;  // records every key read (for the docs test)
};

// The whole text of a hand-written input file (`what`: "scenario", "sweep", ...), refused with
// an InputError naming the file when it is missing, a directory, larger than
// kMaxScenarioBytes, unreadable or empty.
std::string read_input_file(const std::string& path, const std::string& what);

// Parses a hand-written JSON input (scenario, training config, study): nesting bounded, a key
// twice in one object and a number that underflows to 0 refused by JSON pointer, malformed
// text by line and column of `source`. Throws InputError.
nlohmann::json parse_input_json(const std::string& text, const std::string& source);

// Reads and validates `path`. Throws InputError.
ScenarioConfig load_scenario_file(const std::string& path, const LoadOptions& options = {});
// Same, from text; `source` names it in messages.
ScenarioConfig load_scenario_text(const std::string& text, const std::string& source, const LoadOptions& options = {});

// The largest scenario file accepted, so a stray huge file is refused before it is parsed.
inline constexpr std::size_t kMaxScenarioBytes = 16u << 20;
inline constexpr int kMaxNestingDepth = 64;

}  // namespace mite::scenarios
