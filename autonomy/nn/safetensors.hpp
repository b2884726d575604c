#pragma once
// safetensors files: an 8-byte little-endian header length, a JSON header naming each tensor's
// dtype, shape and byte range, then the raw little-endian data. Every size is checked against
// the bytes actually present before anything is allocated; errors name the file and the byte
// offset. Model state is saved and loaded under its state_dict names with strict checks.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "autonomy/nn/layers.hpp"

namespace mite::nn {

enum class DType { f32, i64 };
std::string dtype_name(DType dtype);  // "F32", "I64"

struct NamedTensor {
  std::string name;
  DType dtype = DType::f32;
  Shape shape;
  std::vector<float> f32;         // when dtype == f32
  std::vector<std::int64_t> i64;  // when dtype == i64
};

struct SafetensorsFile {
  std::map<std::string, std::string> metadata;  // "__metadata__"
  std::vector<NamedTensor> tensors;             // in data order
  const NamedTensor* find(const std::string& name) const;
};

struct SafetensorsLimits {
  std::uint64_t max_header_bytes = 16u << 20;  // 16 MiB of JSON
  std::uint64_t max_file_bytes = 1ull << 31;   // 2 GiB
};

// Parses bytes already in memory; `source` names them in error messages.
SafetensorsFile parse_safetensors(std::span<const std::uint8_t> bytes, const std::string& source,
                                  const SafetensorsLimits& limits = {});
SafetensorsFile read_safetensors(const std::string& path, const SafetensorsLimits& limits = {});
// The file's bytes, for parse_safetensors: read in steps, bounded by limits.max_file_bytes, and
// no further than the first 8 bytes (or the header) when those already fail, so that a stream
// such as /dev/zero is refused by its header and not read on to the limit.
std::vector<std::uint8_t> read_safetensors_bytes(const std::string& path, const SafetensorsLimits& limits = {});
std::vector<std::uint8_t> serialise_safetensors(const SafetensorsFile& file);
void write_safetensors(const std::string& path, const SafetensorsFile& file);

// The model's state (parameters, BN buffers, counters) as named tensors, in state order.
SafetensorsFile state_to_safetensors(Layer& model, std::map<std::string, std::string> metadata = {});
// Copies every tensor into the model. Strict: the names must be exactly the model's, each with
// the model's shape and dtype; otherwise throws naming every mismatch (and `source`). The one
// exception: an absent integer counter (BatchNorm's num_batches_tracked) is allowed, as in
// PyTorch, and leaves the model's count unchanged.
void load_state(Layer& model, const SafetensorsFile& file, const std::string& source);

void save_model(Layer& model, const std::string& path, std::map<std::string, std::string> metadata = {});
// Returns the file's metadata.
std::map<std::string, std::string> load_model(Layer& model, const std::string& path);

}  // namespace mite::nn
