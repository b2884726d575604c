#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "sim/sha256.hpp"
#include "sim/trace.hpp"

using namespace mite::sim;

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Trace, HashDependsOnEveryField) {
  auto hash_of = [](Time t, const char* src, const char* kind, std::initializer_list<double> v) {
    Trace tr;
    tr.record(t, src, kind, v);
    return tr.hash();
  };
  const auto base = hash_of(1, "robot/0", "step", {1.0, 2.0});
  EXPECT_EQ(base, hash_of(1, "robot/0", "step", {1.0, 2.0}));
  EXPECT_NE(base, hash_of(2, "robot/0", "step", {1.0, 2.0}));
  EXPECT_NE(base, hash_of(1, "robot/1", "step", {1.0, 2.0}));
  EXPECT_NE(base, hash_of(1, "robot/0", "stop", {1.0, 2.0}));
  EXPECT_NE(base, hash_of(1, "robot/0", "step", {1.0, 2.0000000000000004}));
  EXPECT_NE(base, hash_of(1, "robot/0", "step", {1.0}));
  // Field boundaries are length-prefixed: moving a character between fields changes the hash.
  EXPECT_NE(hash_of(1, "ab", "c", {}), hash_of(1, "a", "bc", {}));
}

TEST(Trace, WritesOneJsonLinePerRecord) {
  const std::string path = ::testing::TempDir() + "/trace_test.jsonl";
  std::remove(path.c_str());
  {
    Trace tr;
    tr.write_jsonl(path);
    tr.record(5, "world", "state", {0.5, -1.0});
    tr.record(7, "robot \"0\"", "depleted");
    EXPECT_EQ(tr.records(), 2u);
    tr.close();
  }
  std::ifstream in(path);
  std::string l1, l2, l3;
  std::getline(in, l1);
  std::getline(in, l2);
  EXPECT_FALSE(std::getline(in, l3));
  EXPECT_EQ(l1, R"({"t_ns":5,"source":"world","kind":"state","values":[0.5,-1]})");
  EXPECT_EQ(l2, R"({"t_ns":7,"source":"robot \"0\"","kind":"depleted","values":[]})");
  std::remove(path.c_str());
}

TEST(Hex64, SixteenDigits) {
  EXPECT_EQ(hex64(0), "0000000000000000");
  EXPECT_EQ(hex64(0xdeadbeefull), "00000000deadbeef");
}
