#include "autonomy/nn/npy.hpp"

#include <bit>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "autonomy/nn/file_io.hpp"

namespace mite::nn {

// Values are copied byte for byte; a big-endian host would need swaps.
static_assert(std::endian::native == std::endian::little, "npy reading assumes a little-endian host");

namespace {

[[noreturn]] void fail(const std::string& source, std::uint64_t offset, const std::string& problem) {
  throw std::invalid_argument(source + ": byte " + std::to_string(offset) + ": " + problem);
}

// The header dict as NumPy writes it: {'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }
// (keys in any order, either quote, optional trailing commas and spaces).
class HeaderParser {
 public:
  HeaderParser(std::string_view text, std::uint64_t base, const std::string& source)
      : text_(text), base_(base), source_(source) {}

  struct Fields {
    std::optional<std::string> descr;
    std::optional<bool> fortran_order;
    std::optional<std::vector<std::uint64_t>> shape;
  };

  Fields parse(std::size_t max_dimensions) {
    Fields f;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::size_t key_at = pos_;
      const std::string key = string_literal();
      expect(':');
      if (key == "descr") {
        f.descr = string_literal();
      } else if (key == "fortran_order") {
        f.fortran_order = boolean();
      } else if (key == "shape") {
        f.shape = tuple(max_dimensions);
      } else {
        fail_at(key_at, "unknown header key '" + key + "' (expected descr, fortran_order, shape)");
      }
      skip_space();
      if (peek() == ',') ++pos_;
    }
    ++pos_;
    skip_space();
    if (pos_ != text_.size()) fail_at(pos_, "unexpected text after the header dict");
    if (!f.descr || !f.fortran_order || !f.shape) fail_at(0, "header needs descr, fortran_order and shape");
    return f;
  }

  [[noreturn]] void fail_at(std::size_t at, const std::string& problem) const { fail(source_, base_ + at, problem); }

 private:
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\t')) ++pos_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail_at(pos_, std::string("expected '") + c + "' in the header");
    ++pos_;
  }
  std::string string_literal() {
    skip_space();
    const char quote = peek();
    if (quote != '\'' && quote != '"') fail_at(pos_, "expected a quoted string in the header");
    const std::size_t end = text_.find(quote, pos_ + 1);
    if (end == std::string_view::npos) fail_at(pos_, "unterminated string in the header");
    std::string out(text_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return out;
  }
  bool boolean() {
    skip_space();
    if (text_.substr(pos_, 4) == "True") return pos_ += 4, true;
    if (text_.substr(pos_, 5) == "False") return pos_ += 5, false;
    fail_at(pos_, "expected True or False in the header");
  }
  std::vector<std::uint64_t> tuple(std::size_t max_dimensions) {
    expect('(');
    std::vector<std::uint64_t> out;
    while (true) {
      skip_space();
      if (peek() == ')') break;
      const std::size_t at = pos_;
      std::uint64_t value = 0;
      if (peek() < '0' || peek() > '9') fail_at(at, "expected a non-negative integer in the shape");
      while (peek() >= '0' && peek() <= '9') {
        const std::uint64_t digit = static_cast<std::uint64_t>(peek() - '0');
        if (value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) fail_at(at, "shape entry too large");
        value = value * 10 + digit;
        ++pos_;
      }
      if (peek() == 'L') ++pos_;  // written by Python 2
      out.push_back(value);
      if (out.size() > max_dimensions) fail_at(at, "more than " + std::to_string(max_dimensions) + " dimensions");
      skip_space();
      if (peek() == ',') ++pos_;
      else if (peek() != ')') fail_at(pos_, "expected ',' or ')' in the shape");
    }
    ++pos_;
    return out;
  }

  std::string_view text_;
  std::uint64_t base_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

}  // namespace

Tensor parse_npy_f32(std::span<const std::uint8_t> bytes, const std::string& source, const NpyLimits& limits) {
  static const char magic[] = "\x93NUMPY";
  if (bytes.size() < 10 || std::memcmp(bytes.data(), magic, 6) != 0) fail(source, 0, "not a .npy file (no \\x93NUMPY magic)");
  const std::uint8_t major = bytes[6];
  if (major < 1 || major > 3) fail(source, 6, "format version " + std::to_string(major) + "." + std::to_string(bytes[7]) +
                                                  " (1.0, 2.0 and 3.0 are read)");
  const std::uint64_t length_bytes = major == 1 ? 2 : 4;
  if (bytes.size() < 8 + length_bytes) fail(source, 8, "file ends inside the header length");
  std::uint64_t header_size = bytes[8] | (static_cast<std::uint64_t>(bytes[9]) << 8);
  if (major > 1) header_size |= (static_cast<std::uint64_t>(bytes[10]) << 16) | (static_cast<std::uint64_t>(bytes[11]) << 24);
  const std::uint64_t header_start = 8 + length_bytes;
  if (header_size > limits.max_header_bytes) {
    fail(source, 8, "header length " + std::to_string(header_size) + " exceeds the limit of " +
                        std::to_string(limits.max_header_bytes));
  }
  if (header_size > bytes.size() - header_start) {
    fail(source, 8, "header length " + std::to_string(header_size) + " runs past the end of the file (" +
                        std::to_string(bytes.size()) + " bytes)");
  }
  const std::string_view text(reinterpret_cast<const char*>(bytes.data() + header_start), header_size);
  HeaderParser parser(text, header_start, source);
  const HeaderParser::Fields f = parser.parse(limits.max_dimensions);
  if (*f.descr != "<f4") {
    fail(source, header_start, "dtype '" + *f.descr + "'; only little-endian float32 ('<f4') is read");
  }
  if (*f.fortran_order) fail(source, header_start, "fortran_order is True; only C-order arrays are read");

  const std::uint64_t data_start = header_start + header_size;
  const std::uint64_t data_size = bytes.size() - data_start;
  std::uint64_t elements = 1;
  Shape shape;
  for (const std::uint64_t e : *f.shape) {
    if (e != 0 && elements > data_size / e) {
      fail(source, data_start, "shape holds more values than the " + std::to_string(data_size) + " data bytes");
    }
    elements *= e;
    shape.push_back(static_cast<std::int64_t>(e));
  }
  if (elements * 4 != data_size) {
    fail(source, data_start + std::min(elements * 4, data_size),
         std::to_string(data_size) + " data bytes for shape " + shape_string(shape) + " of float32 (" +
             std::to_string(elements * 4) + " expected): " + (data_size < elements * 4 ? "truncated" : "trailing bytes"));
  }
  std::vector<float> values(static_cast<std::size_t>(elements));
  if (elements) std::memcpy(values.data(), bytes.data() + data_start, static_cast<std::size_t>(elements * 4));
  return Tensor(shape, std::move(values));
}

Tensor read_npy_f32(const std::string& path, const NpyLimits& limits) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = read_binary_file(path, limits.max_file_bytes);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  return parse_npy_f32(bytes, path, limits);
}

}  // namespace mite::nn
