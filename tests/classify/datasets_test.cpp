// IDX and CIFAR-10 readers on tiny files the test writes itself, truncation and corruption.
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "autonomy/classify/datasets.hpp"
#include "sim/random.hpp"

namespace mite::classify {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("mite_classify_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::vector<std::uint8_t> idx_bytes(std::vector<std::uint32_t> dims, const std::vector<std::uint8_t>& values) {
  std::vector<std::uint8_t> b{0, 0, 0x08, static_cast<std::uint8_t>(dims.size())};
  for (std::uint32_t d : dims)
    for (int shift : {24, 16, 8, 0}) b.push_back(static_cast<std::uint8_t>(d >> shift));
  b.insert(b.end(), values.begin(), values.end());
  return b;
}

void write(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void write_gz(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  gzFile gz = gzopen(path.c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  ASSERT_EQ(gzwrite(gz, bytes.data(), static_cast<unsigned>(bytes.size())), static_cast<int>(bytes.size()));
  gzclose(gz);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::vector<std::uint8_t> ramp(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7);
  return v;
}

TEST(Idx, ReadsPlainAndGzippedFiles) {
  TempDir dir;
  write(dir.file("train-images-idx3-ubyte"), idx_bytes({3, 2, 4}, ramp(24)));
  write_gz(dir.file("train-labels-idx1-ubyte.gz"), idx_bytes({3}, {4, 0, 9}));
  const ImageDataset data = load_fashion_mnist(dir.file(""), true);
  EXPECT_EQ(data.size(), 3);
  EXPECT_EQ(data.height, 2);
  EXPECT_EQ(data.width, 4);
  EXPECT_EQ(data.pixels, ramp(24));
  EXPECT_EQ(data.labels, (std::vector<std::uint8_t>{4, 0, 9}));
  EXPECT_EQ(data.class_names[9], "Ankle boot");
}

TEST(Idx, RejectsTruncatedAndMalformedFiles) {
  const auto good = idx_bytes({2, 3}, ramp(6));
  EXPECT_NO_THROW(parse_idx(good, "a.idx"));
  auto truncated = good;
  truncated.pop_back();
  EXPECT_NE(error_of([&] { parse_idx(truncated, "a.idx"); }).find("a.idx: byte 17: truncated"),
            std::string::npos);
  auto header_cut = std::vector<std::uint8_t>(good.begin(), good.begin() + 6);
  EXPECT_NE(error_of([&] { parse_idx(header_cut, "a.idx"); }).find("truncated IDX header"), std::string::npos);
  auto extra = good;
  extra.push_back(1);
  EXPECT_NE(error_of([&] { parse_idx(extra, "a.idx"); }).find("1 bytes after the declared data"), std::string::npos);
  auto wrong_type = good;
  wrong_type[2] = 0x0d;
  EXPECT_NE(error_of([&] { parse_idx(wrong_type, "a.idx"); }).find("byte 2: IDX element type 0x0d"), std::string::npos);
  // Dimensions whose product overflows 64 bits must not wrap around to a small count.
  const auto huge = idx_bytes({0xffffffffu, 0xffffffffu, 0xffffffffu}, ramp(4));
  EXPECT_NE(error_of([&] { parse_idx(huge, "a.idx"); }).find("truncated"), std::string::npos);
}

TEST(Idx, MutatedHeadersAreParsedOrRefused) {
  const auto good = idx_bytes({4, 3, 2}, ramp(24));
  sim::RandomStream random(3, "test/idx/mutations");
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<std::uint8_t> bytes = good;
    if (trial % 2) bytes.resize(random.uniform_index(bytes.size() + 1));
    if (!bytes.empty()) {  // one changed byte in the header
      bytes[random.uniform_index(std::min<std::size_t>(bytes.size(), 16))] ^= static_cast<std::uint8_t>(1 + random.uniform_index(255));
    }
    try {
      const IdxArray a = parse_idx(bytes, "m.idx");
      std::uint64_t count = 1;
      for (std::int64_t d : a.dims) count *= static_cast<std::uint64_t>(d);
      EXPECT_EQ(count, a.values.size());
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("m.idx: byte ", 0), 0u) << e.what();
    }
  }
}

TEST(Idx, RejectsATruncatedGzipStream) {
  TempDir dir;
  write_gz(dir.file("full.gz"), idx_bytes({64, 8, 8}, ramp(4096)));
  std::vector<std::uint8_t> compressed;
  {
    std::ifstream in(dir.file("full.gz"), std::ios::binary);
    compressed.assign(std::istreambuf_iterator<char>(in), {});
  }
  compressed.resize(compressed.size() / 2);
  write(dir.file("cut.gz"), compressed);
  EXPECT_NE(error_of([&] { read_idx(dir.file("cut.gz")); }).find("gzip stream"), std::string::npos);
  EXPECT_NE(error_of([&] { read_idx(dir.file("missing.gz")); }).find("missing.gz: no such file"), std::string::npos);
}

TEST(Idx, LabelsAreCheckedAgainstTheImages) {
  TempDir dir;
  write(dir.file("i"), idx_bytes({2, 1, 1}, {1, 2}));
  write(dir.file("l"), idx_bytes({3}, {1, 2, 3}));
  write(dir.file("bad"), idx_bytes({2}, {1, 12}));
  EXPECT_NE(error_of([&] { load_idx_dataset(dir.file("i"), dir.file("l"), 10); }).find("2 images but"), std::string::npos);
  EXPECT_NE(error_of([&] { load_idx_dataset(dir.file("i"), dir.file("bad"), 10); }).find("byte 9: label 12"),
            std::string::npos);
}

// A prefix is the first images of the whole read, and reads no further: bytes past it may be
// missing (a cut file) without error, bytes inside it may not.
TEST(Idx, APrefixIsTheFirstImagesAndReadsNoFurther) {
  TempDir dir;
  const std::vector<std::uint8_t> pixels = ramp(10 * 2 * 3);
  const std::vector<std::uint8_t> labels = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3};
  write_gz(dir.file("t10k-images-idx3-ubyte.gz"), idx_bytes({10, 2, 3}, pixels));
  write(dir.file("t10k-labels-idx1-ubyte"), idx_bytes({10}, labels));
  const ImageDataset whole = load_fashion_mnist(dir.file(""), false);
  const DatasetPrefix first4 = load_fashion_mnist_prefix(dir.file(""), false, 4);
  EXPECT_EQ(first4.declared, 10);
  EXPECT_EQ(first4.data.size(), 4);
  EXPECT_EQ(first4.data.height, 2);
  EXPECT_EQ(first4.data.width, 3);
  EXPECT_EQ(first4.data.pixels, std::vector<std::uint8_t>(whole.pixels.begin(), whole.pixels.begin() + 24));
  EXPECT_EQ(first4.data.labels, (std::vector<std::uint8_t>{3, 1, 4, 1}));
  EXPECT_EQ(first4.data.class_names, whole.class_names);
  const DatasetPrefix all = load_fashion_mnist_prefix(dir.file(""), false, 50);  // more than there are
  EXPECT_EQ(all.data.pixels, whole.pixels);
  EXPECT_EQ(all.data.labels, whole.labels);

  std::vector<std::uint8_t> cut_images = idx_bytes({10, 2, 3}, pixels);
  cut_images.resize(16 + 5 * 6);  // five of ten images present
  write(dir.file("cut-images"), cut_images);
  write(dir.file("labels"), idx_bytes({10}, labels));
  EXPECT_EQ(load_idx_prefix(dir.file("cut-images"), dir.file("labels"), 10, 5).data.size(), 5);
  EXPECT_NE(error_of([&] { load_idx_prefix(dir.file("cut-images"), dir.file("labels"), 10, 6); }).find("byte 46: truncated"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_idx_dataset(dir.file("cut-images"), dir.file("labels"), 10); }).find("truncated"),
            std::string::npos);
  // A bad label inside the prefix is refused with its offset; one beyond it is not read.
  std::vector<std::uint8_t> late_bad = labels;
  late_bad[8] = 12;
  write(dir.file("late-bad-labels"), idx_bytes({10}, late_bad));
  EXPECT_EQ(load_idx_prefix(dir.file("cut-images"), dir.file("late-bad-labels"), 10, 5).data.labels.size(), 5u);
  EXPECT_NE(error_of([&] { load_idx_prefix(dir.file("t10k-images-idx3-ubyte.gz"), dir.file("late-bad-labels"), 10, 10); })
                .find("byte 16: label 12"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_idx_prefix(dir.file("labels"), dir.file("labels"), 10, 2); }).find("expected [n, height, width]"),
            std::string::npos);
}

std::vector<std::uint8_t> cifar_records(int n) {
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < n; ++i) {
    bytes.push_back(static_cast<std::uint8_t>(i % 10));
    for (int j = 0; j < 3072; ++j) bytes.push_back(static_cast<std::uint8_t>(i + j));
  }
  return bytes;
}

TEST(Cifar10, ReadsRecords) {
  TempDir dir;
  write(dir.file("test_batch.bin"), cifar_records(3));
  const ImageDataset data = load_cifar10(dir.file(""), false);
  EXPECT_EQ(data.size(), 3);
  EXPECT_EQ(data.channels, 3);
  EXPECT_EQ(data.labels[2], 2);
  EXPECT_EQ(data.pixels[3072 + 1], 2);  // image 1, red plane, pixel 1
}

TEST(Cifar10, RejectsTruncatedFilesAndBadLabels) {
  auto bytes = cifar_records(2);
  bytes.resize(bytes.size() - 100);
  EXPECT_NE(error_of([&] { parse_cifar10(bytes, "c.bin"); }).find("c.bin: byte 3073: truncated record: 2973 of 3073"),
            std::string::npos);
  auto bad = cifar_records(2);
  bad[3073] = 10;
  EXPECT_NE(error_of([&] { parse_cifar10(bad, "c.bin"); }).find("byte 3073: label 10"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_cifar10({}, "c.bin"); }).find("empty"), std::string::npos);
}

TEST(Batches, PadAndNormalise) {
  ImageDataset data;
  data.channels = 1;
  data.height = data.width = 2;
  data.pixels = {0, 255, 51, 102, 255, 255, 255, 255};
  data.labels = {3, 4};
  const std::vector<std::int64_t> indices{1, 0};
  const nn::Tensor x = make_batch(data, indices, {4, 0.5f, 0.5f});
  EXPECT_EQ(x.shape(), (nn::Shape{2, 1, 4, 4}));
  EXPECT_FLOAT_EQ(x.at(0, 0, 0, 0), -1.0f);  // padding is black, normalised
  EXPECT_FLOAT_EQ(x.at(0, 0, 1, 1), 1.0f);
  EXPECT_FLOAT_EQ(x.at(1, 0, 1, 2), 1.0f);
  EXPECT_NEAR(x.at(1, 0, 2, 1), (0.2f - 0.5f) / 0.5f, 1e-6);
  EXPECT_EQ(batch_labels(data, indices), (std::vector<std::int64_t>{4, 3}));
}

TEST(FashionMnist, DebianTestSetLoadsWhenInstalled) {
  const std::string dir = default_fashion_mnist_directory();
  if (!fs::exists(dir + "/t10k-labels-idx1-ubyte.gz")) GTEST_SKIP() << "dataset-fashion-mnist not installed";
  const ImageDataset test = load_fashion_mnist(dir, false);
  EXPECT_EQ(test.size(), 10000);
  EXPECT_EQ(test.height, 28);
  std::vector<int> per_class(10);
  for (std::uint8_t l : test.labels) ++per_class[l];
  for (int c = 0; c < 10; ++c) EXPECT_EQ(per_class[c], 1000);
}

}  // namespace
}  // namespace mite::classify
