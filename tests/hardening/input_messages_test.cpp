// What mite no longer accepts silently (issue 20, point 6) and what it prints (point 11): a key
// twice in one object, a number that underflows to 0, NaN weights in `mite eval`; control
// bytes in keys and names, directories given as files, factors below 1.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "autonomy/nn/safetensors.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/cli/progress.hpp"
#include "sim/printable.hpp"
#include "sim/strict_json.hpp"
#include "tests/support/process.hpp"

namespace {

using mite::scenarios::InputError;
using mite::testing::run_process;
const std::string kSource = MITE_SOURCE_DIR;
const std::string kWeights = kSource + "/models/microbotnet-x032-fashion-mnist/weights.safetensors";

std::string first_problem(const std::string& text) {
  try {
    mite::scenarios::load_scenario_text(text, "t.json");
  } catch (const InputError& e) {
    return e.problems().front();
  }
  return "(accepted)";
}

// A fresh directory by its canonical path (the messages name files by their resolved paths).
std::string temp_dir(const std::string& prefix) {
  return std::filesystem::canonical(mite::testing::make_temp_dir(prefix)).string();
}

std::string write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// --- 6a: duplicate keys ---

TEST(DuplicateKeys, AreRefusedByPathInEveryJsonInput) {
  EXPECT_EQ(first_problem(R"({"duration_s": 1.0, "duration_s": 5.0})"),
            "/duration_s: duplicate key (this object already has it; the last value would silently win)");
  EXPECT_EQ(first_problem(R"({"duration_s": 1, "robots": [{"kind": "body"}, {"kind": "body", "mass_kg": 1, "mass_kg": 2}]})")
                .substr(0, 36),
            "/robots/1/mass_kg: duplicate key (th");
  EXPECT_EQ(first_problem(R"({"duration_s": 1, "world": {"obstacles": [[], {"a~/b": 1, "a~/b": 1}]}})").substr(0, 41),
            "/world/obstacles/1/a~0~1b: duplicate key ");
  // --set values, a sweep, a training config and a safetensors header.
  try {
    mite::scenarios::parse_override(R"(/physics={"dt_s": 0.001, "dt_s": 0.002})");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().front().substr(0, 38), "--set /physics: the value's /dt_s: dup");
  }
  const std::string dir = temp_dir("duplicates");
  write(dir + "/sweep.json", R"({"scenario": "a.json", "seeds": 1, "seeds": 2, "axes": []})");
  const auto sweep = run_process({MITE_BINARY, "sweep", dir + "/sweep.json", "--out", dir + "/out"});
  EXPECT_EQ(sweep.exit_code, 2) << sweep.err;
  EXPECT_NE(sweep.err.find("/seeds: duplicate key"), std::string::npos) << sweep.err;
  write(dir + "/train.json", R"({"training": {"epochs": 1, "epochs": 300}})");
  const auto train = run_process({MITE_BINARY, "train", dir + "/train.json"});
  EXPECT_EQ(train.exit_code, 2) << train.err;
  EXPECT_NE(train.err.find("/training/epochs: duplicate key"), std::string::npos) << train.err;
  const std::string header = R"({"w": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]}, "w": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]}})";
  std::vector<std::uint8_t> bytes(8 + header.size() + 4, 0);
  const std::uint64_t length = header.size();
  std::memcpy(bytes.data(), &length, 8);
  std::memcpy(bytes.data() + 8, header.data(), header.size());
  try {
    mite::nn::parse_safetensors(bytes, "dup.safetensors");
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 47), "dup.safetensors: byte 8: header /w: duplicate k");
  }
}

TEST(DuplicateKeys, TheStrictParserBuildsTheSameDocumentAsThePlainOne) {
  const std::string text = R"({"a": [1, 2.5, {"b": null, "c": [true, false, "x"]}, []], "d": {}, "e": -3, "f": 18446744073709551615})";
  EXPECT_EQ(mite::sim::parse_json_strict<nlohmann::json>(text), nlohmann::json::parse(text));
  EXPECT_EQ(mite::sim::parse_json_strict<nlohmann::ordered_json>(text).dump(), nlohmann::ordered_json::parse(text).dump());
  EXPECT_THROW(mite::sim::parse_json_strict<nlohmann::json>(std::string("{\"a\": 1,}")), nlohmann::json::parse_error);
}

// --- 6d: underflow ---

TEST(NumberUnderflow, IsRefusedByPathAsOverflowIs) {
  EXPECT_EQ(first_problem(R"({"duration_s": 1e-400})"), "/duration_s: 1e-400 is too small for a double: it would read as 0 (underflow)");
  EXPECT_EQ(first_problem(R"({"duration_s": 1, "physics": {"gravity_m_s2": [0, 0, -2.5e-999]}})").substr(0, 38),
            "/physics/gravity_m_s2/2: -2.5e-999 is ");
  // Zero written as zero, and the smallest subnormal, stay numbers.
  EXPECT_EQ(mite::sim::parse_json_strict<nlohmann::json>(std::string("[0.0, -0e-400, 0E5, 5e-324]")),
            nlohmann::json::parse("[0.0, -0.0, 0.0, 5e-324]"));
  try {
    mite::scenarios::parse_override("/duration_s=1e-400");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().front(), "--set /duration_s: the value: 1e-400 is too small for a double: it would read as 0 (underflow)");
  }
}

// --- 6c: mite eval stops on a network output that is not finite ---

TEST(EvalGuard, NanWeightsExitThreeLikeARun) {
  const std::string dir = temp_dir("eval_nan");
  auto weights = mite::nn::read_safetensors(kWeights);
  for (auto& t : weights.tensors)
    if (t.name == "classifier.1.bias") t.f32[3] = std::numeric_limits<float>::quiet_NaN();
  mite::nn::write_safetensors(dir + "/nan.safetensors", weights);
  const auto r = run_process({MITE_BINARY, "eval", dir + "/nan.safetensors", "--limit", "20"});
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("mite: numeric failure: network output is not finite: image 0, logit 3 of 10 is nan"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("top-1"), std::string::npos) << r.out;
  const auto ok = run_process({MITE_BINARY, "eval", kWeights, "--limit", "20"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("top-1"), std::string::npos) << ok.out;
}

// --- 11: messages safe to print ---

TEST(SafeMessages, ControlBytesAreEscapedOnce) {
  using mite::sim::printable;
  EXPECT_EQ(printable(std::string("/dur\0ation", 10)), "/dur\\x00ation");
  EXPECT_EQ(printable("a\x1b[31mred\x07"), "a\\x1b[31mred\\x07");
  EXPECT_EQ(printable("two\nlines\t\r"), "two\\nlines\\t\\r");
  EXPECT_EQ(printable("two\nlines", mite::sim::LineBreaks::keep), "two\nlines");
  EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x9c\x93"), "caf\xc3\xa9 \xe2\x9c\x93");  // UTF-8 stays
  EXPECT_EQ(printable("\xff\xc2\x9b"), "\\xff\\xc2\\x9b");                      // not UTF-8; a C1 control (CSI)
  EXPECT_EQ(printable("\x7f"), "\\x7f");
}

TEST(SafeMessages, KeysWithNulEscAndBelAreEchoedEscapedAndWhole) {
  const std::string dir = temp_dir("control_keys");
  write(dir + "/nul.json", std::string("{\"duration_s\": 1, \"dur\\u0000ation\": 2, \"x\\u001b]0;pwned\\u0007\": 3}"));
  const auto r = run_process({MITE_BINARY, "validate", dir + "/nul.json"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("  /dur\\x00ation: unknown key"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  /x\\x1b]0;pwned\\x07: unknown key"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << "a raw ESC reached the terminal";
  EXPECT_EQ(r.err.find('\x07'), std::string::npos) << "a raw BEL reached the terminal";
  // A name with control bytes, echoed in a duplicate-name problem.
  write(dir + "/names.json", "{\"duration_s\": 1, \"robots\": [{\"kind\": \"body\", \"name\": \"a\\u001bb\"}, "
                             "{\"kind\": \"body\", \"name\": \"a\\u001bb\"}]}");
  const auto names = run_process({MITE_BINARY, "validate", dir + "/names.json"});
  EXPECT_EQ(names.exit_code, 2) << names.err;
  EXPECT_EQ(names.err.find('\x1b'), std::string::npos) << names.err;
}

TEST(SafeMessages, ADirectoryGivenAsAFileIsNamedAsADirectory) {
  const std::string dir = temp_dir("dir_weights");
  std::filesystem::create_directories(dir + "/w");
  const auto r = run_process({MITE_BINARY, "eval", dir + "/w"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/w: is a directory, not a file"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("9223372036854775807"), std::string::npos) << r.err;
}

TEST(SafeMessages, FactorsBelowOneArePrintedAsSuch) {
  EXPECT_EQ(mite::scenarios::realtime_factor_text(0.42), "0.42x");
  EXPECT_EQ(mite::scenarios::realtime_factor_text(0.004), "0.004x");
  EXPECT_EQ(mite::scenarios::realtime_factor_text(2.54), "2.5x");
  EXPECT_EQ(mite::scenarios::realtime_factor_text(53.4), "53x");
  EXPECT_EQ(mite::scenarios::simulation_progress_text(0.5, 10.0, 2.0).substr(0, 30), "sim 0.5/10.0 s, 0.25x real tim");
}

}  // namespace
