#include "autonomy/nn/safetensors.hpp"

#include "autonomy/nn/file_io.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sim/output_file.hpp"
#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"
#include "sim/strict_json.hpp"

namespace mite::nn {

// Tensors are copied byte for byte; a big-endian host would need swaps on every value.
static_assert(std::endian::native == std::endian::little, "safetensors I/O assumes a little-endian host");

namespace {

// Bad input (exit 2). Names from the header are escaped; no message quotes the file's bytes
// before the header has parsed as JSON (the header length is never echoed).
[[noreturn]] void fail(const std::string& source, std::uint64_t offset, const std::string& problem) {
  throw sim::BadInputFile(sim::printable(source) + ": byte " + std::to_string(offset) + ": " + sim::printable(problem));
}

std::uint64_t dtype_size(DType dtype) { return dtype == DType::f32 ? 4 : 8; }

DType parse_dtype(const std::string& name, const std::string& source, std::uint64_t offset,
                  const std::string& tensor) {
  if (name == "F32") return DType::f32;
  if (name == "I64") return DType::i64;
  fail(source, offset, "tensor \"" + tensor + "\" has dtype " + name + "; only F32 and I64 are supported");
}

struct Entry {
  std::string name;
  DType dtype;
  Shape shape;
  std::uint64_t begin, end;
};

}  // namespace

std::string dtype_name(DType dtype) { return dtype == DType::f32 ? "F32" : "I64"; }

const NamedTensor* SafetensorsFile::find(const std::string& name) const {
  for (const NamedTensor& t : tensors)
    if (t.name == name) return &t;
  return nullptr;
}

SafetensorsFile parse_safetensors(std::span<const std::uint8_t> bytes, const std::string& source,
                                  const SafetensorsLimits& limits) {
  if (bytes.size() < 8) fail(source, 0, "file of " + std::to_string(bytes.size()) + " bytes has no 8-byte header length");
  std::uint64_t header_size = 0;
  std::memcpy(&header_size, bytes.data(), 8);
  if (header_size > limits.max_header_bytes) {
    fail(source, 0, "header length exceeds the limit of " + std::to_string(limits.max_header_bytes) + " bytes");
  }
  if (header_size > bytes.size() - 8) {
    fail(source, 0, "header length runs past the end of the file (" + std::to_string(bytes.size()) + " bytes)");
  }
  const char* header_begin = reinterpret_cast<const char*>(bytes.data() + 8);
  nlohmann::json header;
  try {
    header = sim::parse_json_strict<nlohmann::json>(header_begin, header_begin + header_size);
  } catch (const sim::StrictJsonError& e) {  // a tensor named twice, an underflow, deep nesting
    fail(source, 8, std::string("header ") + e.what());
  } catch (const nlohmann::json::parse_error& e) {
    fail(source, 8 + (e.byte > 0 ? e.byte - 1 : 0), "header is not valid JSON: " + sim::json_error_summary(e.what()));
  } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
    fail(source, 8, "header is not valid JSON: " + sim::json_error_summary(e.what()));
  }
  if (!header.is_object()) fail(source, 8, "header is not a JSON object");

  const std::uint64_t data_start = 8 + header_size;
  const std::uint64_t data_size = bytes.size() - data_start;
  SafetensorsFile file;
  std::vector<Entry> entries;
  for (const auto& [name, value] : header.items()) {
    if (name == "__metadata__") {
      if (!value.is_object()) fail(source, 8, "__metadata__ is not an object");
      for (const auto& [key, text] : value.items()) {
        if (!text.is_string()) fail(source, 8, "__metadata__ value \"" + key + "\" is not a string");
        file.metadata[key] = text.get<std::string>();
      }
      continue;
    }
    const std::string where = "tensor \"" + name + "\"";
    if (!value.is_object() || !value.contains("dtype") || !value.contains("shape") || !value.contains("data_offsets")) {
      fail(source, 8, where + " needs dtype, shape and data_offsets");
    }
    if (!value["dtype"].is_string()) fail(source, 8, where + ": dtype is not a string");
    Entry entry{name, parse_dtype(value["dtype"].get<std::string>(), source, 8, name), {}, 0, 0};
    const nlohmann::json& shape = value["shape"];
    if (!shape.is_array()) fail(source, 8, where + ": shape is not an array");
    std::uint64_t elements = 1;
    for (const nlohmann::json& extent : shape) {
      if (!extent.is_number_unsigned()) fail(source, 8, where + ": shape entries must be non-negative integers");
      const std::uint64_t e = extent.get<std::uint64_t>();
      // Bounded by the data actually present, so the product can never overflow unnoticed.
      if (e != 0 && elements > data_size / e) fail(source, 8, where + ": shape holds more values than the file");
      elements *= e;
      entry.shape.push_back(static_cast<std::int64_t>(e));
    }
    const nlohmann::json& offsets = value["data_offsets"];
    if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() ||
        !offsets[1].is_number_unsigned()) {
      fail(source, 8, where + ": data_offsets must be two non-negative integers");
    }
    entry.begin = offsets[0].get<std::uint64_t>();
    entry.end = offsets[1].get<std::uint64_t>();
    if (entry.begin > entry.end || entry.end > data_size) {
      fail(source, data_start + std::min(entry.begin, data_size),
           where + ": data_offsets [" + std::to_string(entry.begin) + ", " + std::to_string(entry.end) +
               "] outside the " + std::to_string(data_size) + " data bytes");
    }
    if (entry.end - entry.begin != elements * dtype_size(entry.dtype)) {
      fail(source, data_start + entry.begin,
           where + ": " + std::to_string(entry.end - entry.begin) + " bytes for shape " +
               shape_string(entry.shape) + " of " + dtype_name(entry.dtype));
    }
    entries.push_back(std::move(entry));
  }
  // The format requires the byte ranges to tile the data section exactly: no gaps, no overlaps.
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  std::uint64_t cursor = 0;
  for (const Entry& e : entries) {
    if (e.begin != cursor) {
      fail(source, data_start + std::min(e.begin, cursor),
           "tensor \"" + e.name + "\" " + (e.begin < cursor ? "overlaps the previous tensor" : "leaves a gap before it"));
    }
    cursor = e.end;
  }
  if (cursor != data_size) fail(source, data_start + cursor, std::to_string(data_size - cursor) + " trailing bytes after the last tensor");

  for (const Entry& e : entries) {
    NamedTensor t;
    t.name = e.name;
    t.dtype = e.dtype;
    t.shape = e.shape;
    const std::uint8_t* src = bytes.data() + data_start + e.begin;
    const std::size_t count = static_cast<std::size_t>((e.end - e.begin) / dtype_size(e.dtype));
    if (e.dtype == DType::f32) {
      t.f32.resize(count);
      if (count) std::memcpy(t.f32.data(), src, count * 4);
    } else {
      t.i64.resize(count);
      if (count) std::memcpy(t.i64.data(), src, count * 8);
    }
    file.tensors.push_back(std::move(t));
  }
  return file;
}

std::vector<std::uint8_t> read_safetensors_bytes(const std::string& path, const SafetensorsLimits& limits) {
  // In steps, so that a stream refused by its header (/dev/zero: an empty header; random bytes:
  // an absurd header length) is not read on to the file limit first.
  sim::BoundedReader reader(path, limits.max_file_bytes);
  std::vector<std::uint8_t> bytes;
  reader.read(bytes, 8);
  std::uint64_t header_size = 0;
  if (bytes.size() == 8) std::memcpy(&header_size, bytes.data(), 8);
  if (bytes.size() < 8 || header_size > limits.max_header_bytes) return bytes;  // the parser refuses these
  reader.read(bytes, header_size);
  const auto* header = reinterpret_cast<const char*>(bytes.data() + 8);
  if (bytes.size() < 8 + header_size || !nlohmann::json::accept(header, header + (bytes.size() - 8))) return bytes;
  reader.read_rest(bytes);
  return bytes;
}

SafetensorsFile read_safetensors(const std::string& path, const SafetensorsLimits& limits) {
  return parse_safetensors(read_safetensors_bytes(path, limits), path, limits);
}

std::vector<std::uint8_t> serialise_safetensors(const SafetensorsFile& file) {
  nlohmann::json header = nlohmann::json::object();
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  std::uint64_t offset = 0;
  std::set<std::string> names;
  for (const NamedTensor& t : file.tensors) {
    if (!names.insert(t.name).second) throw std::invalid_argument("safetensors: duplicate tensor name " + t.name);
    const std::uint64_t count = static_cast<std::uint64_t>(shape_numel(t.shape));
    const std::uint64_t stored = t.dtype == DType::f32 ? t.f32.size() : t.i64.size();
    if (stored != count) throw std::invalid_argument("safetensors: tensor " + t.name + " has the wrong number of values");
    const std::uint64_t bytes = count * dtype_size(t.dtype);
    header[t.name] = {{"dtype", dtype_name(t.dtype)}, {"shape", t.shape}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  std::string text = header.dump();
  // Pad with spaces so the data section starts 8-byte aligned, as the reference writer does.
  while ((8 + text.size()) % 8 != 0) text += ' ';
  std::vector<std::uint8_t> out(8 + text.size() + offset);
  const std::uint64_t header_size = text.size();
  std::memcpy(out.data(), &header_size, 8);
  std::memcpy(out.data() + 8, text.data(), text.size());
  std::uint8_t* cursor = out.data() + 8 + text.size();
  for (const NamedTensor& t : file.tensors) {
    const std::size_t bytes = t.dtype == DType::f32 ? t.f32.size() * 4 : t.i64.size() * 8;
    if (bytes) std::memcpy(cursor, t.dtype == DType::f32 ? static_cast<const void*>(t.f32.data()) : t.i64.data(), bytes);
    cursor += bytes;
  }
  return out;
}

void write_safetensors(const std::string& path, const SafetensorsFile& file) {
  const std::vector<std::uint8_t> bytes = serialise_safetensors(file);
  sim::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

SafetensorsFile state_to_safetensors(Layer& model, std::map<std::string, std::string> metadata) {
  SafetensorsFile file;
  file.metadata = std::move(metadata);
  for (const StateEntry& e : state_of(model)) {
    NamedTensor t;
    t.name = e.name;
    if (e.counter) {
      t.dtype = DType::i64;
      t.i64 = {*e.counter};
    } else {
      t.shape = e.value->shape();
      t.f32 = e.value->values();
    }
    file.tensors.push_back(std::move(t));
  }
  return file;
}

void load_state(Layer& model, const SafetensorsFile& file, const std::string& source) {
  std::vector<StateEntry> entries = state_of(model);
  std::string problems;
  std::set<std::string> expected;
  for (const StateEntry& e : entries) {
    expected.insert(e.name);
    const NamedTensor* t = file.find(e.name);
    // PyTorch treats BatchNorm's num_batches_tracked as optional (many exported state dicts
    // drop it, and it does not affect the outputs): absent, the model keeps its own count.
    if (!t && e.counter) continue;
    if (!t) {
      problems += "\n  missing " + e.name;
      continue;
    }
    const DType want = e.counter ? DType::i64 : DType::f32;
    const Shape want_shape = e.counter ? Shape{} : e.value->shape();
    if (t->dtype != want) problems += "\n  " + e.name + ": dtype " + dtype_name(t->dtype) + ", expected " + dtype_name(want);
    else if (t->shape != want_shape)
      problems += "\n  " + e.name + ": shape " + shape_string(t->shape) + ", expected " + shape_string(want_shape);
  }
  for (const NamedTensor& t : file.tensors)
    if (!expected.count(t.name)) problems += "\n  unexpected " + t.name;
  if (!problems.empty()) throw sim::BadInputFile(sim::printable(source) + ": state does not match the model:" + sim::printable(problems, sim::LineBreaks::keep));
  for (StateEntry& e : entries) {
    const NamedTensor* t = file.find(e.name);
    if (!t) continue;  // an absent counter (see above)
    if (e.counter) {
      *e.counter = t->i64[0];
    } else {
      std::copy(t->f32.begin(), t->f32.end(), e.value->values().begin());
    }
  }
}

void save_model(Layer& model, const std::string& path, std::map<std::string, std::string> metadata) {
  write_safetensors(path, state_to_safetensors(model, std::move(metadata)));
}

std::map<std::string, std::string> load_model(Layer& model, const std::string& path) {
  const SafetensorsFile file = read_safetensors(path);
  load_state(model, file, path);
  return file.metadata;
}

}  // namespace mite::nn
