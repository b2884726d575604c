// Seeds (issue 20, points 6 and 10): `--seed` takes exactly what the scenario's /seed key takes,
// a decimal integer in [0, 2^64 - 1], on every command that has it; and 64-bit seeds that once
// folded to the same 32-bit ODE seed now give different runs.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "scenarios/cli/seed_option.hpp"
#include "tests/support/process.hpp"

namespace mite::testing {
namespace {

const std::string kExamples = std::string(MITE_SOURCE_DIR) + "/scenarios/examples";
const char* const kBadSeeds[] = {"-1", "18446744073709551616", "0x10", "1e3", "+5", "007", "1.0", " 5", "", "99999999999999999999999"};

TEST(SeedOption, TheRuleIsTheSeedKeys) {
  EXPECT_EQ(scenarios::parse_seed("0"), 0u);
  EXPECT_EQ(scenarios::parse_seed("17"), 17u);
  EXPECT_EQ(scenarios::parse_seed("18446744073709551615"), 18446744073709551615ull);
  for (const char* bad : kBadSeeds) EXPECT_FALSE(scenarios::parse_seed(bad)) << '"' << bad << '"';
  EXPECT_EQ(scenarios::seed_problem("-1"), "expected an integer in [0, 18446744073709551615], got \"-1\"");
}

TEST(SeedOption, EveryCommandRefusesWhatSetSeedRefuses) {
  const std::string out = make_temp_dir("seed") + "/out";
  const std::string slide = kExamples + "/slide.json";
  const std::vector<std::vector<std::string>> commands = {
      {MITE_BINARY, "run", slide, "--out", out},
      {MITE_BINARY, "render", kExamples + "/camera_rig.json", "--at", "0", "--out", out + "/f.png"},
      {MITE_BINARY, "learn", kExamples + "/learn/walker_mbrl.json", "--out", out},
  };
  for (const char* bad : {"-1", "18446744073709551616", "0x10"}) {
    // The /seed key's verdict on the same text.
    const auto set = run_process({MITE_BINARY, "run", slide, "--out", out, "--set", std::string("/seed=") + bad});
    EXPECT_EQ(set.exit_code, 2) << bad << "\n" << set.err;
    for (auto argv : commands) {
      argv.insert(argv.end(), {"--seed", bad});
      const auto r = run_process(argv);
      EXPECT_EQ(r.exit_code, 2) << argv[1] << " --seed " << bad << "\n" << r.err;
      EXPECT_NE(r.err.find("--seed: expected an integer in [0, 18446744073709551615], got \"" + std::string(bad) + "\""),
                std::string::npos)
          << argv[1] << "\n" << r.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(SeedOption, TheLargestSeedIsTaken) {
  const std::string out = make_temp_dir("seed") + "/out";
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out, "--seed", "18446744073709551615"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_text_file(out + "/report.json"))["seed"].get<std::uint64_t>(), 18446744073709551615ull);
}

std::string trace_hash_of_slide(const std::string& seed) {
  const std::string out = make_temp_dir("seed_hash") + "/out";
  const auto r = run_process({MITE_BINARY, "run", kExamples + "/slide.json", "--out", out, "--seed", seed});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(read_text_file(out + "/report.json"))["trace_hash"].get<std::string>();
}

// slide.json depends on its seed only through ODE's random (its quickstep reorders the
// contact constraints), which was seeded with the seed's halves XOR-ed together.
TEST(OdeSeed, SeedsThatFoldedAlikeGiveDifferentTraces) {
  EXPECT_NE(trace_hash_of_slide("1"), trace_hash_of_slide("4294967296"));
  EXPECT_NE(trace_hash_of_slide("0"), trace_hash_of_slide("18446744073709551615"));
}

}  // namespace
}  // namespace mite::testing
