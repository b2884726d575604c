// Determinism, regression-tested (Box2D style): every example scenario runs twice; both runs
// must agree with each other and, in a Release build, with the trace hash in tests/golden/.
// To change a golden value on purpose, see docs/DETERMINISM.md.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;

namespace {

std::string trace_hash_of_run(const std::string& scenario) {
  const std::string out = mite::testing::make_temp_dir("golden") + "/out";
  const auto r = run_process({MITE_BINARY, "run", scenario, "--out", out});
  EXPECT_EQ(r.exit_code, 0) << scenario << "\n" << r.err;
  if (r.exit_code != 0) return "";
  const auto report = nlohmann::json::parse(read_text_file(out + "/report.json"));
  std::filesystem::remove_all(out);
  return report["trace_hash"].get<std::string>();
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

TEST(Golden, EveryExampleRepeatsAndMatchesItsGoldenHash) {
  const std::string examples = std::string(MITE_SOURCE_DIR) + "/scenarios/examples";
  const std::string golden_dir = std::string(MITE_SOURCE_DIR) + "/tests/golden";
  const bool release = std::string(MITE_BUILD_TYPE) == "Release";
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(examples)) {
    if (e.path().extension() != ".json") continue;
    const std::string name = e.path().stem().string();
    const std::string first = trace_hash_of_run(e.path().string());
    const std::string second = trace_hash_of_run(e.path().string());
    EXPECT_EQ(first, second) << name << ": two runs of the same binary, scenario and seed differ";
    const std::string golden_file = golden_dir + "/" + name + ".trace_hash";
    ASSERT_TRUE(std::filesystem::exists(golden_file))
        << name << ": no golden hash; if this example is new, write " << first << " to " << golden_file;
    if (release) {
      EXPECT_EQ(first, trim(read_text_file(golden_file)))
          << name << ": trace hash changed. If the change is intended, update " << golden_file
          << " in a commit that says why (docs/DETERMINISM.md).";
    }
    ++checked;
  }
  EXPECT_GE(checked, 2);
}
