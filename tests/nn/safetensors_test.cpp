// safetensors: byte layout, model round trip, strict loading, and rejection of corrupt files.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "autonomy/nn/safetensors.hpp"
#include "tests/nn/gradient_check.hpp"

namespace mite::nn {
namespace {

std::vector<std::uint8_t> file_with_header(const std::string& header, std::vector<std::uint8_t> data = {}) {
  std::vector<std::uint8_t> bytes(8 + header.size() + data.size());
  const std::uint64_t n = header.size();
  std::memcpy(bytes.data(), &n, 8);
  std::copy(header.begin(), header.end(), bytes.begin() + 8);
  std::copy(data.begin(), data.end(), bytes.begin() + 8 + static_cast<std::ptrdiff_t>(header.size()));
  return bytes;
}

std::vector<std::uint8_t> floats(std::initializer_list<float> values) {
  std::vector<std::uint8_t> bytes(values.size() * 4);
  std::memcpy(bytes.data(), std::data(values), bytes.size());
  return bytes;
}

std::string error_of(const std::vector<std::uint8_t>& bytes) {
  try {
    parse_safetensors(bytes, "weights.safetensors");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Safetensors, ReadsTheReferenceLayout) {
  // What the Python library writes for {"a": tensor([1., 2.]), "n": tensor(3)}.
  std::vector<std::uint8_t> data = floats({1.0f, 2.0f});
  const std::int64_t three = 3;
  data.resize(16);
  std::memcpy(data.data() + 8, &three, 8);
  const auto file = parse_safetensors(
      file_with_header(R"({"__metadata__":{"format":"pt"},"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                       R"("n":{"dtype":"I64","shape":[],"data_offsets":[8,16]}})",
                       data),
      "ref");
  ASSERT_EQ(file.tensors.size(), 2u);
  EXPECT_EQ(file.metadata.at("format"), "pt");
  EXPECT_EQ(file.find("a")->f32, (std::vector<float>{1.0f, 2.0f}));
  EXPECT_EQ(file.find("n")->i64, (std::vector<std::int64_t>{3}));
  EXPECT_TRUE(file.find("n")->shape.empty());
}

Sequential small_model() {
  Sequential net;
  net.add(std::make_unique<Conv2d>(Conv2dParams{1, 4, 3, 1, 1, 1}, false));
  net.add(std::make_unique<BatchNorm2d>(4));
  net.add(std::make_unique<SqueezeExcite>(4, 1));
  net.add(std::make_unique<AdaptiveAvgPool2d>(1, 1));
  net.add(std::make_unique<Linear>(4, 3, true));
  return net;
}

TEST(Safetensors, ModelRoundTripIsBitExact) {
  Sequential a = small_model(), b = small_model();
  sim::RandomStream random(1, "test/safetensors");
  a.initialise(random);
  a.forward(testing::random_tensor({2, 1, 5, 5}, random), Mode::train);  // moves the BN statistics
  const auto path = (std::filesystem::temp_directory_path() / "mite_nn_roundtrip.safetensors").string();
  save_model(a, path, {{"model", "small"}});
  const auto metadata = load_model(b, path);
  std::filesystem::remove(path);
  EXPECT_EQ(metadata.at("model"), "small");
  std::vector<StateEntry> sa = state_of(a), sb = state_of(b);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    if (sa[i].counter) {
      EXPECT_EQ(*sa[i].counter, *sb[i].counter);
      EXPECT_EQ(*sb[i].counter, 1);
    } else {
      EXPECT_EQ(0, std::memcmp(sa[i].value->data(), sb[i].value->data(), sa[i].value->numel() * 4)) << sa[i].name;
    }
  }
  const auto bytes = serialise_safetensors(state_to_safetensors(a));
  std::uint64_t header = 0;
  std::memcpy(&header, bytes.data(), 8);
  EXPECT_EQ((8 + header) % 8, 0u);  // data section aligned
}

TEST(Safetensors, StrictLoadNamesEveryMismatch) {
  Sequential net = small_model();
  SafetensorsFile file = state_to_safetensors(net);
  file.tensors[0].shape = {4, 1, 3, 2};
  file.tensors[0].f32.resize(24);
  file.tensors.erase(file.tensors.begin() + 1);  // 1.weight (BN gamma)
  file.tensors.push_back({"extra.weight", DType::f32, {1}, {0.0f}, {}});
  for (NamedTensor& t : file.tensors)
    if (t.name == "1.num_batches_tracked") {
      t.dtype = DType::f32;
      t.f32 = {0.0f};
      t.i64.clear();
    }
  try {
    load_state(net, file, "bad.safetensors");
    FAIL() << "mismatched state loaded";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.safetensors"), std::string::npos);
    EXPECT_NE(m.find("0.weight: shape [4, 1, 3, 2], expected [4, 1, 3, 3]"), std::string::npos) << m;
    EXPECT_NE(m.find("missing 1.weight"), std::string::npos) << m;
    EXPECT_NE(m.find("unexpected extra.weight"), std::string::npos) << m;
    EXPECT_NE(m.find("1.num_batches_tracked: dtype F32, expected I64"), std::string::npos) << m;
  }
}

TEST(Safetensors, RejectsCorruptFiles) {
  const std::string good = R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})";
  EXPECT_EQ(error_of(file_with_header(good, floats({1, 2}))), "");

  EXPECT_NE(error_of({1, 2, 3}).find("byte 0: file of 3 bytes"), std::string::npos);
  // A header length near 2^64 must be refused before any allocation.
  std::vector<std::uint8_t> huge(16, 0xff);
  EXPECT_NE(error_of(huge).find("exceeds the limit"), std::string::npos);
  std::vector<std::uint8_t> past = file_with_header(good, floats({1, 2}));
  past[0] = 200;
  EXPECT_NE(error_of(past).find("runs past the end"), std::string::npos);
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F32",)", {})).find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of(file_with_header("[1,2]")).find("not a JSON object"), std::string::npos);
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F32","shape":[2]}})")).find("data_offsets"), std::string::npos);
  EXPECT_NE(error_of(file_with_header(good, floats({1}))).find("outside the 4 data bytes"), std::string::npos);
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", floats({1, 2})))
                .find("8 bytes for shape [3] of F32"),
            std::string::npos);
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F16","shape":[4],"data_offsets":[0,8]}})", floats({1, 2})))
                .find("dtype F16"),
            std::string::npos);
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F32","shape":[-2],"data_offsets":[0,8]}})", floats({1, 2})))
                .find("non-negative"),
            std::string::npos);
  EXPECT_NE(error_of(file_with_header(good, floats({1, 2, 3}))).find("trailing bytes"), std::string::npos);
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", floats({1, 2})))
                .find("gap"),
            std::string::npos);
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                                      R"("b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
                                      floats({1, 2})))
                .find("overlaps"),
            std::string::npos);
  // A shape whose element count overflows 64 bits is caught by the bound, not wrapped.
  EXPECT_NE(error_of(file_with_header(R"({"a":{"dtype":"F32","shape":[4294967296,4294967296],"data_offsets":[0,8]}})",
                                      floats({1, 2})))
                .find("more values than the file"),
            std::string::npos);
  // Error messages name the byte offset of the problem: here the JSON error at header byte 9.
  EXPECT_NE(error_of(file_with_header(R"({"a": [1,})")).find("byte 1"), std::string::npos);
}

TEST(Safetensors, MutatedFilesAreParsedOrRefusedNeverMisread) {
  Sequential net = small_model();
  const std::vector<std::uint8_t> good = serialise_safetensors(state_to_safetensors(net));
  sim::RandomStream random(9, "test/safetensors/mutations");
  int refused = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::vector<std::uint8_t> bytes = good;
    if (trial % 3 == 0) {
      bytes.resize(random.uniform_index(bytes.size()));
    } else {
      for (int flips = 0; flips < 1 + trial % 4; ++flips) {
        // Mostly the header, where a flip changes sizes and offsets.
        const std::size_t at = random.uniform_index(std::min<std::size_t>(bytes.size(), 8 + 600));
        bytes[at] = static_cast<std::uint8_t>(random.uniform_index(256));
      }
    }
    try {
      const SafetensorsFile file = parse_safetensors(bytes, "mutated");
      for (const NamedTensor& t : file.tensors) {
        EXPECT_EQ(static_cast<std::int64_t>(t.dtype == DType::f32 ? t.f32.size() : t.i64.size()), shape_numel(t.shape));
      }
    } catch (const std::runtime_error& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("mutated: byte ", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(refused, 200);
}

TEST(Safetensors, MissingFileIsNamed) {
  try {
    read_safetensors("/nonexistent/w.safetensors");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/w.safetensors: no such file"), std::string::npos);
  }
}

}  // namespace
}  // namespace mite::nn
