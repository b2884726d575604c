#pragma once
// Image classification datasets: IDX files (MNIST / Fashion-MNIST, optionally gzipped) and the
// CIFAR-10 binary format. Readers check every size against the bytes present before
// allocating and reject truncated or oversized files with the file name and byte offset.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "autonomy/nn/tensor.hpp"

namespace mite::classify {

struct ReadLimits {
  std::uint64_t max_bytes = 1ull << 30;  // decompressed size accepted from one file
};

// Reads a whole file; files ending in ".gz" are inflated with zlib. Throws on a truncated or
// corrupt gzip stream.
std::vector<std::uint8_t> read_file_bytes(const std::string& path, const ReadLimits& limits = {});

// An IDX array of unsigned bytes (type 0x08), the only type the image datasets use.
struct IdxArray {
  std::vector<std::int64_t> dims;
  std::vector<std::uint8_t> values;
};
IdxArray parse_idx(std::span<const std::uint8_t> bytes, const std::string& source);
IdxArray read_idx(const std::string& path, const ReadLimits& limits = {});

// Images as bytes, NCHW, with one label per image.
struct ImageDataset {
  std::int64_t channels = 0, height = 0, width = 0;
  std::int64_t classes = 10;
  std::vector<std::uint8_t> pixels;  // size() * channels * height * width
  std::vector<std::uint8_t> labels;
  std::vector<std::string> class_names;
  std::int64_t size() const { return static_cast<std::int64_t>(labels.size()); }
  std::int64_t image_size() const { return channels * height * width; }
};

// An images file ([n, h, w]) with its labels file ([n]); counts and label range are checked.
ImageDataset load_idx_dataset(const std::string& images_path, const std::string& labels_path, std::int64_t classes);
// `directory` holds {train,t10k}-{images-idx3,labels-idx1}-ubyte[.gz] (Debian:
// /usr/share/datasets/fashion-mnist).
ImageDataset load_fashion_mnist(const std::string& directory, bool train);

// The first min(count, n) images and labels of an IDX pair whose headers declare n images,
// reading (or inflating) no more of either file than that: a scenario's cards show a handful of
// test images, and inflating the whole 7.8 MB test split cost every run that has cards ~0.2 G
// instructions. `declared` receives n. The prefix read is checked as load_idx_dataset checks a
// whole file (sizes, labels in range); what lies beyond it is not read.
struct DatasetPrefix {
  ImageDataset data;
  std::int64_t declared = 0;
};
DatasetPrefix load_idx_prefix(const std::string& images_path, const std::string& labels_path, std::int64_t classes,
                              std::int64_t count);
DatasetPrefix load_fashion_mnist_prefix(const std::string& directory, bool train, std::int64_t count);
std::string default_fashion_mnist_directory();

// The class names of a dataset by its name as training configs and weights' metadata give it
// ("fashion-mnist", "cifar10"), label order; empty for a name it does not know.
std::vector<std::string> dataset_class_names(const std::string& dataset);

// CIFAR-10 binary: records of 1 label byte + 3072 pixel bytes (R, G, B planes of 32x32).
ImageDataset parse_cifar10(std::span<const std::uint8_t> bytes, const std::string& source);
ImageDataset read_cifar10_file(const std::string& path);
// data_batch_1..5.bin (train) or test_batch.bin from `directory`.
ImageDataset load_cifar10(const std::string& directory, bool train);

struct Preprocess {
  std::int64_t pad_to = 0;  // zero-pad each image (centred) to pad_to x pad_to; 0 = keep
  float mean = 0.0f;        // x = (pixel / 255 - mean) / std
  float std = 1.0f;
};

// The images at `indices` as a float tensor [indices.size(), c, h', w'].
nn::Tensor make_batch(const ImageDataset& data, std::span<const std::int64_t> indices, const Preprocess& preprocess);
std::vector<std::int64_t> batch_labels(const ImageDataset& data, std::span<const std::int64_t> indices);

}  // namespace mite::classify
