// Files named on the command line or by a scenario (issue 20): every read is bounded while it
// reads, whatever the file is (/dev/zero, a FIFO, a directory); image headers and weight
// metadata are bounded before anything is decoded or built; every file a scenario names is
// recorded in report.json with its resolved path and sha256, and no message quotes its bytes.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/classify/datasets.hpp"
#include "autonomy/navigate/kitti_io.hpp"
#include "autonomy/nn/safetensors.hpp"
#include "render/image.hpp"
#include "render/image_header.hpp"
#include "sim/bounded_file.hpp"
#include "sim/sha256.hpp"
#include "tests/support/process.hpp"

namespace {

using mite::testing::run_process;
const std::string kSource = MITE_SOURCE_DIR;
const std::string kWeights = kSource + "/models/microbotnet-x032-fashion-mnist/weights.safetensors";

template <typename Read>
std::string bad_input_of(Read read) {
  try {
    read();
  } catch (const mite::sim::BadInputFile& e) {
    return e.what();
  }
  return "(accepted, or refused with another exception)";
}

// The signature and IHDR chunk of a PNG claiming `width` x `height` (no image data: a header
// check must refuse it before anything is decoded).
std::string png_header(std::uint32_t width, std::uint32_t height, int depth = 8, int colour_type = 0) {
  std::string bytes("\x89PNG\r\n\x1a\n", 8);
  const auto be32 = [&](std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) bytes.push_back(static_cast<char>((v >> shift) & 0xFF));
  };
  be32(13);
  bytes += "IHDR";
  be32(width);
  be32(height);
  bytes += {static_cast<char>(depth), static_cast<char>(colour_type), 0, 0, 0};
  be32(0);  // CRC: never reached
  return bytes;
}

// A fresh directory by its canonical path (the messages name files by their resolved paths).
std::string temp_dir(const std::string& prefix) {
  return std::filesystem::canonical(mite::testing::make_temp_dir(prefix)).string();
}

std::string write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string scenario_with_texture(const std::string& texture) {
  return R"({"duration_s": 0.1, "world": {"ground": {"appearance": {"texture": "file", "texture_file": ")" + texture +
         R"("}}}, "robots": [{"kind": "body"}]})";
}

std::string classify_scenario(const std::string& weights) {
  std::string s = mite::testing::read_text_file(kSource + "/tests/scenarios/data/classify_cards.json");
  s.replace(s.find("WEIGHTS"), 7, weights);
  return s;
}

// --- Point 2: reads bounded while reading ---

TEST(BoundedRead, ACharacterDeviceIsCutAtTheLimitWithTheLimitInTheMessage) {
  const auto started = std::chrono::steady_clock::now();
  const std::string m = bad_input_of([] { mite::sim::read_file_bounded("/dev/zero", 1u << 20); });
  EXPECT_EQ(m, "/dev/zero: exceeds the limit of 1048576 bytes (1 MiB) while reading (a character device; stopped reading there)");
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(5));
}

TEST(BoundedRead, DirectoriesAndMissingFilesAreNamedAsSuch) {
  const std::string dir = temp_dir("bounded");
  EXPECT_EQ(bad_input_of([&] { mite::sim::read_bytes_bounded(dir, 100); }), dir + ": is a directory, not a file");
  EXPECT_EQ(bad_input_of([&] { mite::sim::read_bytes_bounded(dir + "/none", 100); }), dir + "/none: no such file");
  write(dir + "/big", std::string(101, 'x'));
  EXPECT_EQ(bad_input_of([&] { mite::sim::read_bytes_bounded(dir + "/big", 100); }),
            dir + "/big: file of 101 bytes exceeds the limit of 100 bytes");
  EXPECT_EQ(mite::sim::read_prefix_bounded(dir + "/big", 10).size(), 10u);
  EXPECT_EQ(mite::sim::read_file_bounded(dir + "/big", 101).size(), 101u);
}

TEST(BoundedRead, AFifoIsReadAndBounded) {
  const std::string dir = temp_dir("fifo");
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // No writer: an empty read, not a hang.
  EXPECT_EQ(mite::sim::read_file_bounded(fifo, 100), "");
}

TEST(BoundedRead, EveryCommandRefusesDevZeroQuicklyWithExitTwo) {
  const std::string dir = temp_dir("devzero");
  struct Case {
    std::vector<std::string> argv;
    std::string expected;
  };
  write(dir + "/sweep.json", R"({"scenario": "/dev/zero", "axes": [{"pointer": "/duration_s", "values": [1]}]})");
  write(dir + "/mask.json", R"({"duration_s": 0.1, "robots": [{"kind": "rig", "camera": {"width": 64, "height": 64},
    "tasks": [{"kind": "visual_odometry", "detector": "slipd", "slipd_mask": "/dev/zero"}]}]})");
  write(dir + "/texture.json", scenario_with_texture("/dev/zero"));
  write(dir + "/weights.json", classify_scenario("/dev/zero"));
  const std::vector<Case> cases = {
      {{MITE_BINARY, "run", "/dev/zero", "--out", dir + "/out"}, "/dev/zero: exceeds the limit of 16777216 bytes (16 MiB) while reading"},
      {{MITE_BINARY, "validate", "/dev/urandom"}, "/dev/urandom: exceeds the limit of 16777216 bytes"},
      {{MITE_BINARY, "sweep", dir + "/sweep.json", "--out", dir + "/sweep_out"}, "/dev/zero: exceeds the limit of 16777216 bytes"},
      {{MITE_BINARY, "validate", dir + "/mask.json"}, "/robots/0/tasks/0/slipd_mask: /dev/zero: exceeds the limit of 1048576 bytes"},
      {{MITE_BINARY, "validate", dir + "/texture.json"}, "/world/ground/appearance/texture_file: image file /dev/zero: exceeds the limit of 67108864 bytes"},
      // Refused by its first 8 bytes (an empty header), not read on to the 2 GiB weights limit.
      {{MITE_BINARY, "validate", dir + "/weights.json"}, "/robots/0/tasks/0/weights: /dev/zero: byte 8: header is not valid JSON"},
      {{MITE_BINARY, "eval", "/dev/zero", "--limit", "1"}, "/dev/zero: byte 8: header is not valid JSON"},
      {{MITE_BINARY, "eval", "/dev/urandom", "--limit", "1"}, "/dev/urandom: byte 0: header length exceeds the limit"},
      {{MITE_BINARY, "train", "/dev/zero"}, "/dev/zero: exceeds the limit of 16777216 bytes"},
  };
  for (const Case& c : cases) {
    const auto started = std::chrono::steady_clock::now();
    const auto r = run_process(c.argv);
    EXPECT_EQ(r.exit_code, 2) << c.argv[1] << " " << c.argv[2] << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.argv[1] << " " << c.argv[2] << "\n" << r.err;
    EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(60)) << c.argv[2];
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/sweep_out"));
}

TEST(BoundedRead, BinaryParsersReadDevZeroOnlyToTheirLimit) {
  EXPECT_NE(bad_input_of([] { mite::classify::read_idx("/dev/zero", {1u << 20}); }).find("exceeds the limit of 1048576 bytes"),
            std::string::npos);
  EXPECT_NE(bad_input_of([] { mite::navigate::read_kitti_poses("/dev/zero"); }).find("exceeds the limit of 67108864 bytes"),
            std::string::npos);
  // Safetensors: refused by its first 8 bytes (an empty header), not read on to the file limit.
  EXPECT_EQ(bad_input_of([] { mite::nn::read_safetensors("/dev/zero", {1u << 16, 1u << 20}); }).rfind("/dev/zero: byte 8: header is not valid JSON", 0),
            0u);
}

// --- Point 4: image headers checked before decoding ---

TEST(ImageHeader, SizeDepthAndColourAreReadAndBounded) {
  const auto check = [](const std::string& bytes) {
    return mite::render::check_image_header(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), "t.png");
  };
  const auto h = check(png_header(640, 480, 16, 6));
  EXPECT_EQ(h.width, 640);
  EXPECT_EQ(h.height, 480);
  EXPECT_EQ(h.bit_depth, 16);
  EXPECT_EQ(h.channels, 4);
  EXPECT_EQ(bad_input_of([&] { check(png_header(30000, 30000)); }),
            "image file 't.png': PNG of 30000 x 30000 pixels exceeds the limit of 8192 pixels a side and 16777216 pixels in all");
  EXPECT_NE(bad_input_of([&] { check(png_header(8192, 4096)); }).find("exceeds the limit"), std::string::npos);
  EXPECT_NE(bad_input_of([&] { check(png_header(10, 10, 16, 3)); }).find("colour type 3 with bit depth 16"), std::string::npos);
  EXPECT_NE(bad_input_of([&] { check(png_header(0, 10)); }).find("empty image"), std::string::npos);
  EXPECT_EQ(bad_input_of([&] { check("root:x:0:0:root:/root:/bin/bash\n"); }), "image file 't.png': not a PNG file (only PNG images are read)");
  EXPECT_NE(bad_input_of([&] { check(png_header(10, 10).substr(0, 20)); }).find("truncated PNG header"), std::string::npos);
}

TEST(ImageHeader, AHugePngIsRefusedAtValidationByTheKeyThatNamesIt) {
  const std::string dir = temp_dir("huge_png");
  write(dir + "/huge.png", png_header(30000, 30000));
  write(dir + "/texture.json", scenario_with_texture("huge.png"));
  const auto texture = run_process({MITE_BINARY, "validate", dir + "/texture.json"});
  EXPECT_EQ(texture.exit_code, 2) << texture.err;
  EXPECT_NE(texture.err.find("/world/ground/appearance/texture_file: image file '" + dir + "/huge.png': PNG of 30000 x 30000"),
            std::string::npos)
      << texture.err;
  write(dir + "/card.json", R"({"duration_s": 0.1, "world": {"cards": [{"image": {"file": "huge.png"}, "label": 1}]},
    "robots": [{"kind": "body"}]})");
  const auto card = run_process({MITE_BINARY, "run", dir + "/card.json", "--out", dir + "/out"});
  EXPECT_EQ(card.exit_code, 2) << card.err;
  EXPECT_NE(card.err.find("/world/cards/0/image/file: image file '" + dir + "/huge.png': PNG of 30000 x 30000"), std::string::npos)
      << card.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST(ImageHeader, AValidPngStillDecodesToItsHeaderSize) {
  const std::string dir = temp_dir("small_png");
  mite::render::write_png(dir + "/small.png", mite::render::make_image(7, 5, 1, 100));
  const mite::render::Image image = mite::render::read_image(dir + "/small.png", 1);
  EXPECT_EQ(image.width, 7);
  EXPECT_EQ(image.height, 5);
  EXPECT_EQ(image.pixels.front(), 100);
}

// --- Point 7: weight metadata bounded before a model is built; weight refusals exit 2 ---

std::string weights_with(const std::string& dir, const std::string& entry, const std::string& key, const nlohmann::json& value) {
  auto file = mite::nn::read_safetensors(kWeights);
  nlohmann::json j = nlohmann::json::parse(file.metadata.at(entry));
  j[key] = value;
  file.metadata[entry] = j.dump();
  const std::string path = dir + "/" + key + ".safetensors";
  mite::nn::write_safetensors(path, file);
  return path;
}

TEST(WeightMetadata, EveryFieldIsBoundedBeforeTheModelIsBuiltAndEvalExitsTwo) {
  const std::string dir = temp_dir("metadata");
  struct Case {
    std::string entry, key;
    nlohmann::json value;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"mite.model", "classes", 1e9, "metadata mite.model/classes: expected an integer in [2, 1000]"},
      {"mite.model", "width", 1e4, "metadata mite.model/width: expected a number in [0.05, 4]"},
      {"mite.model", "input_channels", 1000000, "metadata mite.model/input_channels: expected an integer in [1, 3]"},
      {"mite.model", "input_size", -5, "metadata mite.model/input_size: expected an integer in [8, 256]"},
      {"mite.preprocess", "pad_to", 1000000, "metadata mite.preprocess/pad_to: expected an integer in [1, 256]"},
      {"mite.preprocess", "std", 0, "metadata mite.preprocess/std: expected a number in [1e-06, 10]"},
  };
  for (const Case& c : cases) {
    const std::string path = weights_with(dir, c.entry, c.key, c.value);
    const auto r = run_process({MITE_BINARY, "eval", path, "--limit", "1"});
    EXPECT_EQ(r.exit_code, 2) << c.key << "\n" << r.err;
    EXPECT_NE(r.err.find(path + ": " + c.expected), std::string::npos) << c.key << "\n" << r.err;
    write(dir + "/scenario.json", classify_scenario(path));
    const auto v = run_process({MITE_BINARY, "validate", dir + "/scenario.json"});
    EXPECT_EQ(v.exit_code, 2) << c.key << "\n" << v.err;
    EXPECT_NE(v.err.find("/robots/0/tasks/0/weights: " + path + ": " + c.expected), std::string::npos) << v.err;
  }
}

TEST(WeightMetadata, AMismatchedStateAndABadIdxFileExitTwo) {
  const std::string dir = temp_dir("weights_refused");
  const std::string path = weights_with(dir, "mite.model", "classes", 7);  // the head has 10 outputs
  const auto r = run_process({MITE_BINARY, "eval", path, "--limit", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("state does not match the model"), std::string::npos) << r.err;
  write(dir + "/t10k-images-idx3-ubyte", std::string("\0\0\x08\x03\0\0\0\x01\0\0\0\x1c\0\0\0\x1c", 16));  // truncated
  write(dir + "/t10k-labels-idx1-ubyte", std::string("\0\0\x08\x01\0\0\0\x01\x00", 9));
  const auto idx = run_process({MITE_BINARY, "eval", kWeights, "--directory", dir});
  EXPECT_EQ(idx.exit_code, 2) << idx.err;
  EXPECT_NE(idx.err.find(dir + "/t10k-images-idx3-ubyte: byte 16: truncated"), std::string::npos) << idx.err;
}

// --- Point 8: provenance of every file a scenario names; no file contents in messages ---

TEST(InputProvenance, ReportListsEveryInputFileWithItsResolvedPathAndSha256) {
  const std::string dir = temp_dir("provenance");
  std::filesystem::create_directories(dir + "/sub");
  std::filesystem::copy_file(kWeights, dir + "/w.safetensors");
  mite::render::write_png(dir + "/tile.png", mite::render::make_image(8, 8, 1, 90));
  std::string scenario = classify_scenario("../w.safetensors");
  const std::string ground = R"("appearance": {"texture": "value_noise", "texture_period_m": 0.2})";
  scenario.replace(scenario.find(ground), ground.size(), R"("appearance": {"texture_file": "../tile.png"})");
  write(dir + "/sub/scenario.json", scenario);
  const auto r = run_process({MITE_BINARY, "run", dir + "/sub/scenario.json", "--out", dir + "/out", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(mite::testing::read_text_file(dir + "/out/report.json"));
  const auto& inputs = report.at("scenario").at("inputs");
  ASSERT_EQ(inputs.size(), 2u) << inputs.dump(1);
  const std::string& canonical_dir = dir;
  EXPECT_EQ(inputs[0].at("key"), "/world/ground/appearance/texture_file");
  EXPECT_EQ(inputs[0].at("path"), canonical_dir + "/tile.png");
  EXPECT_EQ(inputs[0].at("sha256"), mite::sim::sha256_hex(mite::testing::read_text_file(dir + "/tile.png")));
  EXPECT_EQ(inputs[1].at("key"), "/robots/0/tasks/0/weights");
  EXPECT_EQ(inputs[1].at("path"), canonical_dir + "/w.safetensors");
  EXPECT_EQ(inputs[1].at("sha256"), mite::sim::sha256_hex(mite::testing::read_text_file(kWeights)));
}

TEST(InputProvenance, AFileOutsideTheProjectIsRefusedWithoutQuotingIt) {
  const std::string dir = temp_dir("passwd");
  write(dir + "/secret", "root:x:0:0:root:/root:/bin/bash\n");
  write(dir + "/scenario.json", classify_scenario("secret"));
  const auto r = run_process({MITE_BINARY, "validate", dir + "/scenario.json"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/robots/0/tasks/0/weights: " + dir + "/secret: byte 0: header length exceeds the limit of 16777216 bytes"),
            std::string::npos)
      << r.err;
  // Neither the text nor the 8 bytes read as a number (0x303a783a746f6f72).
  EXPECT_EQ(r.err.find("root"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("3475222254926655346"), std::string::npos) << r.err;
  write(dir + "/mask.json", R"({"duration_s": 0.1, "robots": [{"kind": "rig", "camera": {"width": 64, "height": 64},
    "tasks": [{"kind": "visual_odometry", "detector": "slipd", "slipd_mask": "secret"}]}]})");
  const auto mask = run_process({MITE_BINARY, "validate", dir + "/mask.json"});
  EXPECT_EQ(mask.exit_code, 2) << mask.err;
  EXPECT_EQ(mask.err.find("root"), std::string::npos) << mask.err;
  write(dir + "/poses.txt", "1 0 0 root 0 1 0 0 0 0 1 0\n");
  const std::string poses = bad_input_of([&] { mite::navigate::read_kitti_poses(dir + "/poses.txt"); });
  EXPECT_EQ(poses, dir + "/poses.txt:1: field 4 is not a finite number");
}

}  // namespace
