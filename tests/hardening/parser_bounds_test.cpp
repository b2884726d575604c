// Parsers refuse hostile inputs with a message and before allocating what the input claims:
// scenario arrays and nesting, safetensors header and shape sizes, IDX dimensions, gzip bombs,
// CIFAR-10 records and KITTI numbers.
#include <gtest/gtest.h>

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "autonomy/classify/datasets.hpp"
#include "autonomy/navigate/kitti_io.hpp"
#include "autonomy/nn/safetensors.hpp"
#include "scenarios/config/load.hpp"
#include "tests/support/process.hpp"

using mite::scenarios::InputError;

namespace {

// The first problem of the InputError `load` throws ("" if it does not throw one).
template <typename Load>
std::string first_problem(Load load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.problems().empty() ? "(no problems)" : e.problems().front();
  }
  return "";
}

template <typename Read>
std::string runtime_error_of(Read read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string minimal_scenario_with(const std::string& extra_top_level_members) {
  return R"({"duration_s": 1, )" + extra_top_level_members + "}";
}

std::vector<std::uint8_t> safetensors_with_header(const std::string& header, std::size_t data_bytes) {
  std::vector<std::uint8_t> bytes(8 + header.size() + data_bytes, 0);
  const std::uint64_t length = header.size();
  std::memcpy(bytes.data(), &length, 8);
  std::memcpy(bytes.data() + 8, header.data(), header.size());
  return bytes;
}

// `bytes` as a gzip stream (zlib's deflate with the gzip wrapper).
std::string gzip(const std::string& bytes) {
  std::string out(compressBound(static_cast<uLong>(bytes.size())) + 64, '\0');
  z_stream stream{};
  if (deflateInit2(&stream, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("deflateInit2");
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  stream.avail_in = static_cast<uInt>(bytes.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&stream, Z_FINISH);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  if (status != Z_STREAM_END) throw std::runtime_error("deflate");
  return out;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = mite::testing::make_temp_dir("hardening") + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace

TEST(ScenarioBounds, MoreObstaclesThanTheBoundAreRefusedByCount) {
  std::string obstacles = "[";
  for (int i = 0; i <= 100000; ++i) obstacles += i == 0 ? "{}" : ",{}";
  obstacles += "]";
  const std::string problem = first_problem([&] {
    mite::scenarios::load_scenario_text(minimal_scenario_with(R"("world": {"obstacles": )" + obstacles + "}"), "big.json");
  });
  EXPECT_EQ(problem, "/world/obstacles: expected at most 100000 items, got 100001");
}

TEST(ScenarioBounds, NestingDeeperThanTheLimitIsRefusedWithItsPosition) {
  const int depth = mite::scenarios::kMaxNestingDepth;
  const std::string too_deep = std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']');
  const std::string problem = first_problem([&] {
    mite::scenarios::load_scenario_text(minimal_scenario_with(R"("name": )" + too_deep), "deep.json");
  });
  // The top-level object is level 1, so the 64th '[' (column 26 + 64 after `{"duration_s": 1, "name": `)
  // is level 65.
  EXPECT_EQ(problem, "deep.json:1:" + std::to_string(26 + depth) + ": JSON nested deeper than 64 levels");
  // One '[' less is level 64: parsed, and then refused for its type, not its depth.
  const std::string deepest_allowed = std::string(static_cast<std::size_t>(depth - 1), '[') +
                                      std::string(static_cast<std::size_t>(depth - 1), ']');
  EXPECT_EQ(first_problem([&] {
              mite::scenarios::load_scenario_text(minimal_scenario_with(R"("name": )" + deepest_allowed), "deep.json");
            }),
            "/name: expected a string, got an array");
}

// Refused by parse_override as the parser meets level 65, like nesting in a file: applying the
// value to the scenario copies it recursively, which overflowed the stack under ASan (8 MB,
// larger frames) at 100 000 levels.
TEST(ScenarioBounds, ADeeplyNestedSetValueIsRefusedWithoutOverflowingTheStack) {
  const std::string deep(100000, '[');
  EXPECT_EQ(first_problem([&] { mite::scenarios::parse_override("/name=" + deep + std::string(100000, ']')); }),
            "--set /name: the value is nested deeper than 64 levels");
  // At the limit the value is taken, and refused for its type like any other.
  mite::scenarios::LoadOptions options;
  options.overrides.push_back(mite::scenarios::parse_override("/name=" + std::string(64, '[') + std::string(64, ']')));
  EXPECT_EQ(first_problem([&] { mite::scenarios::load_scenario_text(minimal_scenario_with(R"("seed": 1)"), "s.json", options); }),
            "/name: expected a string, got an array");
}

TEST(SafetensorsBounds, AHeaderLengthBeyondTheLimitIsRefusedBeforeReading) {
  std::vector<std::uint8_t> bytes(16, 0);
  const std::uint64_t huge = std::uint64_t{1} << 62;
  std::memcpy(bytes.data(), &huge, 8);
  const std::string error = runtime_error_of([&] { mite::nn::parse_safetensors(bytes, "huge.safetensors"); });
  // The limit, not the 8 bytes read as a number: a file that is not safetensors (/etc/passwd)
  // must not have its first bytes echoed (issue 20).
  EXPECT_NE(error.find("huge.safetensors: byte 0: header length exceeds the limit of 16777216 bytes"), std::string::npos) << error;
  EXPECT_EQ(error.find("4611686018427387904"), std::string::npos) << error;
}

TEST(SafetensorsBounds, AShapeWhoseProductOverflowsIsRefusedNotAllocated) {
  // 2^32 * 2^32 * 2^32 wraps to 0 in 64 bits; with data_offsets [0, 0] a wrapping check would accept it.
  const auto bytes = safetensors_with_header(
      R"({"w": {"dtype": "F32", "shape": [4294967296, 4294967296, 4294967296], "data_offsets": [0, 0]}})", 0);
  const std::string error = runtime_error_of([&] { mite::nn::parse_safetensors(bytes, "wrap.safetensors"); });
  EXPECT_NE(error.find("shape holds more values than the file"), std::string::npos) << error;
}

TEST(SafetensorsBounds, DataOffsetsPastTheEndAreRefused) {
  const auto bytes = safetensors_with_header(R"({"w": {"dtype": "F32", "shape": [4], "data_offsets": [0, 16]}})", 8);
  const std::string error = runtime_error_of([&] { mite::nn::parse_safetensors(bytes, "short.safetensors"); });
  EXPECT_NE(error.find("outside the 8 data bytes"), std::string::npos) << error;
}

TEST(IdxBounds, DimensionsClaimingMoreThanThePresentBytesAreRefused) {
  const std::vector<std::uint8_t> bytes = {0, 0, 8, 3, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 1, 2};
  const std::string error = runtime_error_of([&] { mite::classify::parse_idx(bytes, "huge.idx"); });
  EXPECT_NE(error.find("huge.idx: byte 18: truncated"), std::string::npos) << error;
}

TEST(IdxBounds, AGzipBombStopsAtTheDecompressionLimit) {
  const std::string bomb = gzip(std::string(4u << 20, '\0'));  // 4 MiB of zeros in a few kilobytes
  ASSERT_LT(bomb.size(), 64u << 10);
  const std::string path = write_file("bomb.idx.gz", bomb);
  const std::string error = runtime_error_of([&] { mite::classify::read_idx(path, {.max_bytes = 1u << 20}); });
  EXPECT_NE(error.find("decompressed data exceeds the limit of 1048576 bytes"), std::string::npos) << error;
}

TEST(IdxBounds, ATruncatedGzipStreamIsRefused) {
  const std::string valid = gzip(std::string("\0\0\x08\x01\0\0\0\x03\x07\x08\x09", 11));
  const std::string path = write_file("cut.idx.gz", valid.substr(0, valid.size() - 4));  // part of the trailer gone
  const std::string error = runtime_error_of([&] { mite::classify::read_idx(path); });
  EXPECT_NE(error.find("gzip stream"), std::string::npos) << error;
}

TEST(CifarBounds, ALabelOutsideTenClassesIsRefusedWithItsOffset) {
  std::vector<std::uint8_t> bytes(2 * 3073, 0);
  bytes[3073] = 10;
  const std::string error = runtime_error_of([&] { mite::classify::parse_cifar10(bytes, "batch.bin"); });
  EXPECT_NE(error.find("batch.bin: byte 3073: label 10 outside [0, 10)"), std::string::npos) << error;
}

TEST(CifarBounds, APartialRecordIsRefused) {
  const std::vector<std::uint8_t> bytes(3073 + 100, 0);
  const std::string error = runtime_error_of([&] { mite::classify::parse_cifar10(bytes, "batch.bin"); });
  EXPECT_NE(error.find("truncated record: 100 of 3073 bytes"), std::string::npos) << error;
}

TEST(KittiBounds, NonFiniteAndOutOfRangeNumbersAreRefusedWithTheirLine) {
  for (const std::string bad : {"nan", "inf", "-inf", "1e999", "0x10", "1,5"}) {
    const std::string path = write_file("poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 " + bad + " 0 1 0 0 0 0 1 0\n");
    const std::string error = runtime_error_of([&] { mite::navigate::read_kitti_poses(path); });
    // The line and field, not the text (a file named by a scenario may be anything).
    EXPECT_NE(error.find(path + ":2: field 4 is not a finite number"), std::string::npos) << bad << ": " << error;
  }
}

TEST(KittiBounds, ACalibrationWithoutAPositiveFocalLengthIsRefused) {
  const std::string path = write_file("calib.txt", "P0: -1 0 0 0 0 1 0 0 0 0 1 0\n");
  const std::string error = runtime_error_of([&] { mite::navigate::read_kitti_calibration(path); });
  EXPECT_NE(error.find("P0 has a non-positive focal length"), std::string::npos) << error;
}
