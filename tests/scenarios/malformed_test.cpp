// Every file in tests/scenarios/malformed is refused by `mite validate` and `mite run` with
// exit code 2, a message naming the JSON path (or file position), and no output written.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::run_process;

namespace {
const std::string kDir = std::string(MITE_SOURCE_DIR) + "/tests/scenarios/malformed";

nlohmann::json cases() {
  return nlohmann::json::parse(mite::testing::read_text_file(kDir + "/cases.json.manifest"))["cases"];
}
}  // namespace

TEST(Malformed, CorpusHasAtLeastThirtyCases) { EXPECT_GE(cases().size(), 30u); }

TEST(Malformed, EveryCaseIsRefusedWithItsPathAndWritesNothing) {
  for (const auto& c : cases()) {
    const std::string file = kDir + "/" + c["file"].get<std::string>();
    std::vector<std::string> extra;
    if (c.contains("args")) extra = c["args"].get<std::vector<std::string>>();

    std::vector<std::string> validate = {MITE_BINARY, "validate", file};
    validate.insert(validate.end(), extra.begin(), extra.end());
    const auto v = run_process(validate);
    EXPECT_EQ(v.exit_code, 2) << c["file"] << "\n" << v.err;
    for (const auto& expected : c["expect"])
      EXPECT_NE(v.err.find(expected.get<std::string>()), std::string::npos)
          << c["file"] << ": expected message containing\n  " << expected << "\ngot\n" << v.err;

    const std::string out = mite::testing::make_temp_dir("malformed") + "/out";
    std::vector<std::string> run = {MITE_BINARY, "run", file, "--out", out};
    run.insert(run.end(), extra.begin(), extra.end());
    const auto r = run_process(run);
    EXPECT_EQ(r.exit_code, 2) << c["file"] << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c["file"] << ": output directory was created";
  }
}

TEST(Malformed, ADirectoryIsNotAScenario) {
  const auto r = run_process({MITE_BINARY, "validate", kDir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

TEST(Malformed, AMissingFileIsNamed) {
  const auto r = run_process({MITE_BINARY, "run", kDir + "/no_such.json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such.json: no such file"), std::string::npos) << r.err;
}
