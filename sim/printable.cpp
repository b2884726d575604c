#include "sim/printable.hpp"

#include <cstdint>
#include <cstdio>

namespace mite::sim {
namespace {

void append_hex(std::string& out, unsigned char byte) {
  char buf[5];
  std::snprintf(buf, sizeof buf, "\\x%02x", byte);
  out += buf;
}

// Length of the well-formed UTF-8 sequence at text[i] (0 if it is not one), and its code point.
std::size_t utf8_sequence(std::string_view text, std::size_t i, std::uint32_t& code) {
  const auto c = static_cast<unsigned char>(text[i]);
  std::size_t extra;
  if (c >= 0xC2 && c <= 0xDF) { extra = 1; code = c & 0x1Fu; }
  else if (c >= 0xE0 && c <= 0xEF) { extra = 2; code = c & 0x0Fu; }
  else if (c >= 0xF0 && c <= 0xF4) { extra = 3; code = c & 0x07u; }
  else return 0;
  if (i + extra >= text.size()) return 0;
  for (std::size_t k = 1; k <= extra; ++k) {
    const auto d = static_cast<unsigned char>(text[i + k]);
    if ((d & 0xC0u) != 0x80u) return 0;
    code = (code << 6) | (d & 0x3Fu);
  }
  if ((extra == 2 && code < 0x800) || (extra == 3 && (code < 0x10000 || code > 0x10FFFF)) || (code >= 0xD800 && code <= 0xDFFF))
    return 0;
  return extra + 1;
}

}  // namespace

std::string printable(std::string_view text, LineBreaks line_breaks) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
    } else if (c == '\n' && line_breaks == LineBreaks::keep) {
      out += '\n';
      ++i;
    } else if (c == '\n') {
      out += "\\n";
      ++i;
    } else if (c == '\t') {
      out += "\\t";
      ++i;
    } else if (c == '\r') {
      out += "\\r";
      ++i;
    } else if (c < 0x80) {  // the other C0 controls and DEL
      append_hex(out, c);
      ++i;
    } else {
      std::uint32_t code = 0;
      const std::size_t length = utf8_sequence(text, i, code);
      if (length == 0 || (code >= 0x80 && code <= 0x9F)) {  // not UTF-8, or a C1 control (U+0080..U+009F)
        append_hex(out, c);
        ++i;
        continue;
      }
      out.append(text.substr(i, length));
      i += length;
    }
  }
  return out;
}

}  // namespace mite::sim
