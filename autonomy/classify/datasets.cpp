#include "autonomy/classify/datasets.hpp"

#include "autonomy/nn/file_io.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"

namespace mite::classify {
namespace {

// Bad input (exit 2), naming the file (escaped) and the byte offset.
[[noreturn]] void fail(const std::string& source, std::uint64_t offset, const std::string& problem) {
  throw sim::BadInputFile(sim::printable(source) + ": byte " + std::to_string(offset) + ": " + problem);
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Inflates a gzip file (its members one after another) read whole and bounded, to at most
// `limit` bytes: beyond that a whole read fails, a prefix read (`prefix`) stops.
std::vector<std::uint8_t> inflate_gzip_file(const std::string& path, std::uint64_t limit, bool prefix) {
  const std::vector<std::uint8_t> compressed = sim::read_bytes_bounded(path, ReadLimits{}.max_bytes);
  std::vector<std::uint8_t> out;
  z_stream z{};
  if (inflateInit2(&z, 15 + 16) != Z_OK) throw std::runtime_error(path + ": zlib cannot start inflating");
  z.next_in = const_cast<Bytef*>(compressed.data());
  z.avail_in = static_cast<uInt>(std::min<std::size_t>(compressed.size(), 1u << 30));
  std::vector<std::uint8_t> chunk(1 << 16);
  int status = Z_OK;
  while (true) {
    z.next_out = chunk.data();
    z.avail_out = static_cast<uInt>(chunk.size());
    status = inflate(&z, Z_NO_FLUSH);
    const std::size_t n = chunk.size() - z.avail_out;
    if (status != Z_OK && status != Z_STREAM_END && !(status == Z_BUF_ERROR && n > 0)) break;
    if (out.size() + n > limit) {
      if (prefix) {
        out.insert(out.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(limit - out.size()));
        status = Z_STREAM_END;
        break;
      }
      inflateEnd(&z);
      fail(path, out.size(), "decompressed data exceeds the limit of " + std::to_string(limit) + " bytes");
    }
    out.insert(out.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(n));
    if (status == Z_STREAM_END) {
      if (z.avail_in == 0) break;
      inflateReset(&z);  // another gzip member follows
    }
  }
  const std::string message = z.msg ? z.msg : "unexpected end of data";
  inflateEnd(&z);
  if (status == Z_STREAM_END) return out;
  // A stream cut short ends with Z_BUF_ERROR: no input left before the end of the stream.
  if (status == Z_BUF_ERROR || (status == Z_OK && z.avail_in == 0))
    fail(path, out.size(), "truncated gzip stream (" + message + ")");
  fail(path, out.size(), "corrupt gzip stream (" + message + ")");
}

// At most `limit` bytes from the start of a file, inflated if it ends in ".gz".
std::vector<std::uint8_t> read_prefix(const std::string& path, std::uint64_t limit) {
  if (ends_with(path, ".gz")) return inflate_gzip_file(path, limit, true);
  return sim::read_prefix_bounded(path, limit);
}

std::uint32_t big_endian_u32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

}  // namespace

std::vector<std::uint8_t> read_file_bytes(const std::string& path, const ReadLimits& limits) {
  if (ends_with(path, ".gz")) return inflate_gzip_file(path, limits.max_bytes, false);
  return nn::read_binary_file(path, limits.max_bytes);
}

IdxArray parse_idx(std::span<const std::uint8_t> bytes, const std::string& source) {
  if (bytes.size() < 4) fail(source, 0, "IDX file of " + std::to_string(bytes.size()) + " bytes has no magic number");
  if (bytes[0] != 0 || bytes[1] != 0) fail(source, 0, "not an IDX file (magic must start with two zero bytes)");
  if (bytes[2] != 0x08) {
    char type[8];
    std::snprintf(type, sizeof type, "0x%02x", bytes[2]);
    fail(source, 2, std::string("IDX element type ") + type + " unsupported (only unsigned byte, 0x08)");
  }
  const std::size_t rank = bytes[3];
  if (rank == 0 || rank > 4) fail(source, 3, "IDX rank " + std::to_string(rank) + " outside 1..4");
  const std::size_t header = 4 + 4 * rank;
  if (bytes.size() < header) fail(source, bytes.size(), "truncated IDX header (" + std::to_string(rank) + " dimensions)");
  IdxArray array;
  const std::uint64_t available = bytes.size() - header;
  std::uint64_t count = 1;
  for (std::size_t d = 0; d < rank; ++d) {
    const std::uint32_t extent = big_endian_u32(bytes.data() + 4 + 4 * d);
    // Anything above the bytes present is truncation anyway; capping keeps the product exact.
    if (extent != 0 && count > available / extent) {
      fail(source, bytes.size(), "truncated: the dimensions declare more values than the " +
                                     std::to_string(available) + " data bytes present");
    }
    count *= extent;
    array.dims.push_back(extent);
  }
  if (count > available) fail(source, bytes.size(), "truncated: " + std::to_string(count) + " values declared, " + std::to_string(available) + " present");
  if (count < available) fail(source, header + count, std::to_string(available - count) + " bytes after the declared data");
  array.values.assign(bytes.begin() + static_cast<std::ptrdiff_t>(header), bytes.end());
  return array;
}

IdxArray read_idx(const std::string& path, const ReadLimits& limits) {
  return parse_idx(read_file_bytes(path, limits), path);
}

namespace {

// The header of an unsigned-byte IDX file and the first `records` records after it.
IdxArray read_idx_prefix(const std::string& path, std::int64_t records) {
  const std::vector<std::uint8_t> head = read_prefix(path, 4 + 4 * 4);
  if (head.size() < 4) fail(path, 0, "IDX file of " + std::to_string(head.size()) + " bytes has no magic number");
  const std::size_t rank = head[3];
  if (head[0] != 0 || head[1] != 0 || head[2] != 0x08 || rank == 0 || rank > 4) {
    return parse_idx(head, path);  // reports the bad magic, type or rank as a whole-file read would
  }
  const std::size_t header = 4 + 4 * rank;
  if (head.size() < header) fail(path, head.size(), "truncated IDX header (" + std::to_string(rank) + " dimensions)");
  std::uint64_t record = 1;
  std::vector<std::int64_t> dims;
  for (std::size_t d = 0; d < rank; ++d) {
    const std::uint32_t extent = big_endian_u32(head.data() + 4 + 4 * d);
    dims.push_back(extent);
    // Bounded before it can overflow: each factor is < 2^32 and the product stays <= 2^30.
    if (d > 0) {
      record *= extent;
      if (record > (1ull << 30)) fail(path, 4 + 4 * d, "records larger than 1 GiB");
    }
  }
  const auto take = static_cast<std::uint64_t>(std::clamp<std::int64_t>(records, 0, dims[0]));
  if (take > 0 && record > (1ull << 30) / take) fail(path, 4, "the prefix of " + std::to_string(take) + " records exceeds 1 GiB");
  const std::uint64_t need = header + take * record;
  std::vector<std::uint8_t> bytes = read_prefix(path, need);
  if (bytes.size() < need) {
    fail(path, bytes.size(), "truncated: " + std::to_string(take) + " records need " + std::to_string(need) + " bytes");
  }
  IdxArray array;
  array.dims = dims;
  array.values.assign(bytes.begin() + static_cast<std::ptrdiff_t>(header), bytes.end());
  return array;
}

// Images and labels read from an IDX pair (whole or a prefix), checked against each other.
ImageDataset assemble_idx(IdxArray images, IdxArray labels, const std::string& images_path, const std::string& labels_path,
                          std::int64_t classes) {
  if (images.dims.size() != 3) fail(images_path, 3, "expected [n, height, width] images");
  if (labels.dims.size() != 1) fail(labels_path, 3, "expected [n] labels");
  if (images.dims[0] != labels.dims[0]) {
    throw sim::BadInputFile(sim::printable(images_path) + ": " + std::to_string(images.dims[0]) + " images but " +
                            sim::printable(labels_path) + " has " + std::to_string(labels.dims[0]) + " labels");
  }
  for (std::size_t i = 0; i < labels.values.size(); ++i) {
    if (labels.values[i] >= classes) {
      fail(labels_path, 8 + i, "label " + std::to_string(labels.values[i]) + " outside [0, " + std::to_string(classes) + ")");
    }
  }
  ImageDataset data;
  data.channels = 1;
  data.height = images.dims[1];
  data.width = images.dims[2];
  data.classes = classes;
  data.pixels = std::move(images.values);
  data.labels = std::move(labels.values);
  return data;
}

// {train,t10k}-KIND-ubyte, or its .gz when the plain file is absent.
std::string fashion_mnist_file(const std::string& directory, bool train, const std::string& kind) {
  const std::string base = directory + "/" + (train ? "train" : "t10k") + "-" + kind + "-ubyte";
  std::error_code ec;
  return std::filesystem::exists(base, ec) ? base : base + ".gz";
}

const std::vector<std::string> kFashionMnistClasses = {"T-shirt/top", "Trouser", "Pullover", "Dress", "Coat",
                                                       "Sandal",      "Shirt",   "Sneaker",  "Bag",   "Ankle boot"};
const std::vector<std::string> kCifar10Classes = {"airplane", "automobile", "bird", "cat", "deer", "dog", "frog", "horse", "ship", "truck"};

}  // namespace

ImageDataset load_idx_dataset(const std::string& images_path, const std::string& labels_path, std::int64_t classes) {
  return assemble_idx(read_idx(images_path), read_idx(labels_path), images_path, labels_path, classes);
}

DatasetPrefix load_idx_prefix(const std::string& images_path, const std::string& labels_path, std::int64_t classes,
                              std::int64_t count) {
  IdxArray images = read_idx_prefix(images_path, count);
  DatasetPrefix prefix;
  prefix.declared = images.dims.empty() ? 0 : images.dims[0];
  prefix.data = assemble_idx(std::move(images), read_idx_prefix(labels_path, count), images_path, labels_path, classes);
  return prefix;
}

std::string default_fashion_mnist_directory() { return "/usr/share/datasets/fashion-mnist"; }

std::vector<std::string> dataset_class_names(const std::string& dataset) {
  if (dataset == "fashion-mnist") return kFashionMnistClasses;
  if (dataset == "cifar10") return kCifar10Classes;
  return {};
}

ImageDataset load_fashion_mnist(const std::string& directory, bool train) {
  ImageDataset data = load_idx_dataset(fashion_mnist_file(directory, train, "images-idx3"),
                                       fashion_mnist_file(directory, train, "labels-idx1"), 10);
  data.class_names = kFashionMnistClasses;
  return data;
}

DatasetPrefix load_fashion_mnist_prefix(const std::string& directory, bool train, std::int64_t count) {
  DatasetPrefix prefix = load_idx_prefix(fashion_mnist_file(directory, train, "images-idx3"),
                                         fashion_mnist_file(directory, train, "labels-idx1"), 10, count);
  prefix.data.class_names = kFashionMnistClasses;
  return prefix;
}

ImageDataset parse_cifar10(std::span<const std::uint8_t> bytes, const std::string& source) {
  constexpr std::size_t record = 1 + 3 * 32 * 32;
  if (bytes.empty()) fail(source, 0, "empty CIFAR-10 file");
  if (bytes.size() % record != 0) {
    fail(source, bytes.size() / record * record,
         "truncated record: " + std::to_string(bytes.size() % record) + " of " + std::to_string(record) + " bytes");
  }
  const std::size_t n = bytes.size() / record;
  ImageDataset data;
  data.channels = 3;
  data.height = data.width = 32;
  data.classes = 10;
  data.class_names = kCifar10Classes;
  data.labels.resize(n);
  data.pixels.resize(n * (record - 1));
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* r = bytes.data() + i * record;
    if (r[0] >= 10) fail(source, i * record, "label " + std::to_string(r[0]) + " outside [0, 10)");
    data.labels[i] = r[0];
    std::copy(r + 1, r + record, data.pixels.begin() + static_cast<std::ptrdiff_t>(i * (record - 1)));
  }
  return data;
}

ImageDataset read_cifar10_file(const std::string& path) { return parse_cifar10(read_file_bytes(path), path); }

ImageDataset load_cifar10(const std::string& directory, bool train) {
  if (!train) return read_cifar10_file(directory + "/test_batch.bin");
  ImageDataset all;
  for (int b = 1; b <= 5; ++b) {
    ImageDataset part = read_cifar10_file(directory + "/data_batch_" + std::to_string(b) + ".bin");
    if (b == 1) {
      all = std::move(part);
      continue;
    }
    all.labels.insert(all.labels.end(), part.labels.begin(), part.labels.end());
    all.pixels.insert(all.pixels.end(), part.pixels.begin(), part.pixels.end());
  }
  return all;
}

nn::Tensor make_batch(const ImageDataset& data, std::span<const std::int64_t> indices, const Preprocess& p) {
  const std::int64_t h = std::max(data.height, p.pad_to), w = std::max(data.width, p.pad_to);
  const std::int64_t top = (h - data.height) / 2, left = (w - data.width) / 2;
  const float background = (0.0f - p.mean) / p.std;
  nn::Tensor batch({static_cast<std::int64_t>(indices.size()), data.channels, h, w}, background);
  for (std::size_t b = 0; b < indices.size(); ++b) {
    const std::int64_t index = indices[b];
    if (index < 0 || index >= data.size()) throw std::out_of_range("image index " + std::to_string(index) + " outside the dataset");
    const std::uint8_t* image = data.pixels.data() + index * data.image_size();
    for (std::int64_t c = 0; c < data.channels; ++c)
      for (std::int64_t y = 0; y < data.height; ++y)
        for (std::int64_t x = 0; x < data.width; ++x)
          batch.at(static_cast<std::int64_t>(b), c, y + top, x + left) =
              (static_cast<float>(image[(c * data.height + y) * data.width + x]) / 255.0f - p.mean) / p.std;
  }
  return batch;
}

std::vector<std::int64_t> batch_labels(const ImageDataset& data, std::span<const std::int64_t> indices) {
  std::vector<std::int64_t> labels;
  labels.reserve(indices.size());
  for (std::int64_t i : indices) labels.push_back(data.labels.at(static_cast<std::size_t>(i)));
  return labels;
}

}  // namespace mite::classify
