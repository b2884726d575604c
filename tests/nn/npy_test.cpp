// .npy reading: what NumPy writes is read back exactly; every malformed array is refused with
// the file and the byte offset named, before anything is allocated.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "autonomy/nn/npy.hpp"

namespace mite::nn {
namespace {

// An array as numpy.save writes it (format 1.0, or 2.0 with a 4-byte header length), the header
// padded with spaces and a newline to a multiple of 64 bytes.
std::vector<std::uint8_t> npy(const std::string& dict, const std::vector<float>& values, int major = 1,
                              std::size_t drop_bytes = 0) {
  const std::size_t prefix = major == 1 ? 10 : 12;
  std::string header = dict;
  while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::vector<std::uint8_t> out = {0x93, 'N', 'U', 'M', 'P', 'Y', static_cast<std::uint8_t>(major), 0};
  const std::uint32_t n = static_cast<std::uint32_t>(header.size());
  out.push_back(n & 0xff);
  out.push_back((n >> 8) & 0xff);
  if (major > 1) {
    out.push_back((n >> 16) & 0xff);
    out.push_back((n >> 24) & 0xff);
  }
  out.insert(out.end(), header.begin(), header.end());
  const std::size_t data = out.size();
  out.resize(data + values.size() * 4);
  if (!values.empty()) std::memcpy(out.data() + data, values.data(), values.size() * 4);
  out.resize(out.size() - drop_bytes);
  return out;
}

const std::string kDict = "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 1, 3), }";
const std::vector<float> kValues = {0.5f, -1.25f, 3.0f, 1e-7f, -0.0f, 42.0f};

std::string refusal(const std::vector<std::uint8_t>& bytes) {
  try {
    parse_npy_f32(bytes, "x.npy");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Npy, ReadsWhatNumpyWrites) {
  for (const int major : {1, 2, 3}) {
    const Tensor t = parse_npy_f32(npy(kDict, kValues, major), "x.npy");
    EXPECT_EQ(t.shape(), (Shape{1, 2, 1, 3})) << major;
    EXPECT_EQ(t.values(), kValues) << major;
  }
  // Keys in another order, double quotes, no trailing comma, a 1-tuple.
  const Tensor t = parse_npy_f32(npy("{\"shape\": (6,), \"fortran_order\": False, \"descr\": \"<f4\"}", kValues), "x.npy");
  EXPECT_EQ(t.shape(), (Shape{6}));
}

TEST(Npy, MalformedArraysAreRefusedWithTheFileOffset) {
  struct Case {
    std::vector<std::uint8_t> bytes;
    std::string expected;
  };
  std::vector<std::uint8_t> absurd = npy(kDict, kValues, 2);
  absurd[8] = absurd[9] = absurd[10] = 0xff;  // a 16 MiB header length
  std::vector<std::uint8_t> past_end = npy(kDict, kValues);
  past_end[9] = 0x7f;  // 32 KiB, more than the file holds
  const std::vector<Case> cases = {
      {npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2, 1, 3), }", kValues), "byte 10: dtype '<f8'"},
      {npy("{'descr': '>f4', 'fortran_order': False, 'shape': (1, 2, 1, 3), }", kValues), "byte 10: dtype '>f4'"},
      {npy("{'descr': '<f4', 'fortran_order': True, 'shape': (1, 2, 1, 3), }", kValues), "byte 10: fortran_order"},
      {npy(kDict, kValues, 1, 4), "truncated"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 1, 2), }", kValues), "trailing bytes"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999, 99999999999), }", kValues),
       "more values than"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1, -2), }", kValues), "non-negative integer"},
      {npy("{'descr': '<f4', 'shape': (6,), }", kValues), "needs descr, fortran_order and shape"},
      {npy("{'descr': '<f4', 'fortran_order': False, 'shape': (6,), 'x': 1}", kValues), "unknown header key 'x'"},
      {absurd, "byte 8: header length 16777215 exceeds the limit"},
      {past_end, "runs past the end of the file"},
      {npy(kDict, kValues, 4), "byte 6: format version 4.0"},
      {{'P', 'K', 3, 4, 0, 0, 0, 0, 0, 0, 0}, "byte 0: not a .npy file"},
  };
  for (const Case& c : cases) {
    const std::string message = refusal(c.bytes);
    EXPECT_EQ(message.rfind("x.npy: byte ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  // The truncation is reported where the data ends.
  const std::vector<std::uint8_t> truncated = npy(kDict, kValues, 1, 4);
  EXPECT_NE(refusal(truncated).find("byte " + std::to_string(truncated.size())), std::string::npos) << refusal(truncated);
}

TEST(Npy, MissingFileIsBadInput) { EXPECT_THROW(read_npy_f32("/nonexistent/x.npy"), std::invalid_argument); }

}  // namespace
}  // namespace mite::nn
