#include "sim/trace.hpp"

#include <cstdio>
#include <stdexcept>

namespace mite::sim {

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

void Trace::write_jsonl(const std::string& path) { out_.emplace(path, std::size_t{1} << 20); }

void Trace::close() {
  if (out_) {
    out_->flush();
    out_.reset();
  }
}

namespace {
void append_json_string(std::string& line, std::string_view s) {
  line += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') {
      line += '\\';
      line += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      line += buf;
    } else {
      line += c;
    }
  }
  line += '"';
}
}  // namespace

void Trace::record(Time t, std::string_view source, std::string_view kind, std::span<const double> values) {
  hash_.add_i64(t);
  hash_.add_string(source);
  hash_.add_string(kind);
  hash_.add_u64(values.size());
  for (double v : values) hash_.add_double(v);
  ++records_;
  if (!out_) return;
  std::string line = "{\"t_ns\":" + std::to_string(t) + ",\"source\":";
  append_json_string(line, source);
  line += ",\"kind\":";
  append_json_string(line, kind);
  line += ",\"values\":[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    char buf[32];
    // %.17g round-trips a double; non-finite values are written as null (JSON has no NaN).
    if (values[i] == values[i] && values[i] - values[i] == 0.0)
      std::snprintf(buf, sizeof buf, "%.17g", values[i]);
    else
      std::snprintf(buf, sizeof buf, "null");
    if (i) line += ',';
    line += buf;
  }
  line += "]}\n";
  out_->write(line);
}

}  // namespace mite::sim
