// `mite eval WEIGHTS --input FILE.npy`: PyTorch's logits for the fixtures' inputs, and bad arrays
// refused with exit code 2 and the file offset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/process.hpp"

using mite::testing::read_text_file;
using mite::testing::run_process;

namespace {

const std::string kReference = std::string(MITE_SOURCE_DIR) + "/tests/classify/data/pytorch/reference";

// numpy.save's format 1.0 for a float32 C-order array.
void write_npy(const std::string& path, const std::vector<std::int64_t>& shape, const std::vector<float>& values,
               const std::string& descr = "<f4") {
  std::string dims;
  for (const std::int64_t d : shape) dims += std::to_string(d) + ", ";
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const char length[2] = {static_cast<char>(header.size() & 0xff), static_cast<char>(header.size() >> 8)};
  out.write(length, 2);
  out << header;
  out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * 4));
}

TEST(CliEval, InputArrayGivesPytorchsLogitsAndArgmax) {
  const auto fixture = nlohmann::json::parse(read_text_file(kReference + "/mobilenet_v1_x0125.json"));
  const std::string dir = mite::testing::make_temp_dir("cli_eval");
  write_npy(dir + "/x.npy", fixture["input_shape"].get<std::vector<std::int64_t>>(),
            fixture["inputs"].get<std::vector<float>>());
  const auto r = run_process({MITE_BINARY, "eval", kReference + "/mobilenet_v1_x0125.safetensors", "--input",
                              dir + "/x.npy", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = nlohmann::json::parse(r.out);
  EXPECT_EQ(result["images"], 2);
  EXPECT_EQ(result["argmax"], fixture["argmax"]);
  const std::vector<float> theirs = fixture["logits"].get<std::vector<float>>();
  std::size_t i = 0;
  for (const auto& row : result["logits"])
    for (const auto& v : row) EXPECT_NEAR(v.get<double>(), theirs.at(i++), 1e-4);
  EXPECT_EQ(i, theirs.size());
  // Without --json: a line per image.
  const auto text = run_process({MITE_BINARY, "eval", kReference + "/mobilenet_v1_x0125.safetensors", "--input",
                                 dir + "/x.npy"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("1: argmax " + std::to_string(fixture["argmax"][1].get<int>())), std::string::npos) << text.out;
}

TEST(CliEval, BadArraysAreRefusedWithExitTwoAndTheOffset) {
  const std::string dir = mite::testing::make_temp_dir("cli_eval_bad");
  const std::string weights = kReference + "/mobilenet_v1_x0125.safetensors";
  const std::vector<float> image(3 * 32 * 32, 0.5f);
  write_npy(dir + "/f8.npy", {1, 3, 32, 32}, std::vector<float>(2 * image.size()), "<f8");
  write_npy(dir + "/channels.npy", {3, 1, 32, 32}, image);
  write_npy(dir + "/rank.npy", {3, 32, 32}, image);
  write_npy(dir + "/truncated.npy", {2, 3, 32, 32}, image);
  struct Case {
    std::string file, expected;
  };
  for (const Case& c : {Case{"f8.npy", "byte 10: dtype '<f8'"}, Case{"channels.npy", "(N, 3, H, W)"},
                        Case{"rank.npy", "expected (N, C, H, W)"}, Case{"truncated.npy", "truncated"},
                        Case{"missing.npy", "missing.npy"}}) {
    const auto r = run_process({MITE_BINARY, "eval", weights, "--input", dir + "/" + c.file, "--json"});
    EXPECT_EQ(r.exit_code, 2) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

}  // namespace
