#include "scenarios/config/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/printable.hpp"

namespace mite::scenarios {
namespace {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Array indices become `*` so that /robots/0/mass_kg and /robots/1/mass_kg are one key.
std::string pattern_of(const std::string& path) {
  std::string pattern;
  pattern.reserve(path.size());
  for (std::size_t i = 0; i < path.size();) {
    // A token runs from one '/' to the next; one made only of digits is an array index.
    const std::size_t end = std::min(path.find('/', i + 1), path.size());
    const bool is_index = path[i] == '/' && end > i + 1 &&
                          path.find_first_not_of("0123456789", i + 1) >= end;
    pattern += is_index ? std::string("/*") : path.substr(i, end - i);
    i = end;
  }
  return pattern;
}

}  // namespace

void Problems::add(const std::string& path, const std::string& message) {
  messages.push_back(sim::printable(path) + ": " + sim::printable(message, sim::LineBreaks::keep));
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe(bool integer) const {
  const std::string noun = integer ? "an integer" : "a number";
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return noun + " in " + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
  if (has_lo) return noun + (lo_open ? " > " : " >= ") + format_number(lo);
  if (has_hi) return noun + (hi_open ? " < " : " <= ") + format_number(hi);
  return noun;
}

void add_field_problems(Problems& problems, const std::string& path, std::size_t problems_before,
                        const std::vector<std::string>& messages) {
  if (problems.messages.size() != problems_before) return;
  for (const auto& m : messages) problems.messages.push_back(sim::printable(path) + "/" + sim::printable(m, sim::LineBreaks::keep));
}

std::string json_pointer_escape(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string describe_value(const Json& v) {
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_null()) return "null";
  std::string s = v.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

ObjectReader::ObjectReader(const Json* node, std::string path, Problems& problems)
    : node_(node), path_(std::move(path)), problems_(problems) {
  if (node_ && !node_->is_object()) {
    problems_.add(path_.empty() ? "/" : path_, "expected an object, got " + describe_value(*node_));
    node_ = nullptr;
  }
}

void ObjectReader::record_pattern(const std::string& key) const {
  if (problems_.key_patterns) problems_.key_patterns->insert(pattern_of(child_path(key)));
}

bool ObjectReader::has(const std::string& key) const { return node_ && node_->contains(key); }

const Json* ObjectReader::lookup(const std::string& key) {
  known_.push_back(key);
  record_pattern(key);
  if (!node_) return nullptr;
  auto it = node_->find(key);
  return it == node_->end() ? nullptr : &*it;
}

double ObjectReader::number(const std::string& key, double fallback, Range range) {
  const Json* v = lookup(key);
  if (!v) return fallback;
  if (!v->is_number() || !range.contains(v->get<double>())) {
    problems_.add(child_path(key), "expected " + range.describe(false) + ", got " + describe_value(*v));
    return fallback;
  }
  return v->get<double>();
}

double ObjectReader::required_number(const std::string& key, Range range) {
  if (present() && !has(key)) {
    lookup(key);
    problems_.add(child_path(key), "missing required key (" + range.describe(false) + ")");
    return range.contains(1.0) ? 1.0 : range.lo;
  }
  return number(key, 0.0, range);
}

std::int64_t ObjectReader::integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
  const Json* v = lookup(key);
  if (!v) return fallback;
  const Range range = Range::closed(static_cast<double>(lo), static_cast<double>(hi));
  const bool whole = v->is_number_integer() ||
                     (v->is_number_float() && std::isfinite(v->get<double>()) && std::floor(v->get<double>()) == v->get<double>());
  if (!whole || !range.contains(v->get<double>())) {
    problems_.add(child_path(key), "expected " + range.describe(true) + ", got " + describe_value(*v));
    return fallback;
  }
  return v->is_number_unsigned() ? static_cast<std::int64_t>(v->get<std::uint64_t>()) : v->get<std::int64_t>();
}

std::uint64_t ObjectReader::unsigned_integer(const std::string& key, std::uint64_t fallback) {
  const Json* v = lookup(key);
  if (!v) return fallback;
  if (v->is_number_unsigned()) return v->get<std::uint64_t>();
  if (v->is_number_integer() && v->get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v->get<std::int64_t>());
  problems_.add(child_path(key), "expected an integer in [0, 18446744073709551615], got " + describe_value(*v));
  return fallback;
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
  const Json* v = lookup(key);
  if (!v) return fallback;
  if (!v->is_boolean()) {
    problems_.add(child_path(key), "expected true or false, got " + describe_value(*v));
    return fallback;
  }
  return v->get<bool>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  const Json* v = lookup(key);
  if (!v) return fallback;
  if (!v->is_string()) {
    problems_.add(child_path(key), "expected a string, got " + describe_value(*v));
    return fallback;
  }
  return v->get<std::string>();
}

std::string ObjectReader::choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) {
  const Json* v = lookup(key);
  if (!v) return fallback;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  if (!v->is_string()) {
    problems_.add(child_path(key), "expected one of " + list + ", got " + describe_value(*v));
    return fallback;
  }
  const auto s = v->get<std::string>();
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    std::string message = "expected one of " + list + ", got " + describe_value(*v);
    if (auto m = did_you_mean(s, allowed)) message += " (did you mean \"" + *m + "\"?)";
    problems_.add(child_path(key), message);
    return fallback;
  }
  return s;
}

std::string ObjectReader::required_choice(const std::string& key, const std::vector<std::string>& allowed) {
  if (present() && !has(key)) {
    lookup(key);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    problems_.add(child_path(key), "missing required key (one of " + list + ")");
    return allowed.front();
  }
  return choice(key, allowed.front(), allowed);
}

namespace {

// An array of N numbers in `range` at `path` (a problem per element that is not one).
template <int N>
Eigen::Matrix<double, N, 1> fixed_vector(const Json* v, const std::string& path, const Eigen::Matrix<double, N, 1>& fallback,
                                         Range range, Problems& problems) {
  if (!v) return fallback;
  if (!v->is_array() || v->size() != N) {
    problems.add(path, "expected an array of " + std::to_string(N) + " numbers, got " + describe_value(*v));
    return fallback;
  }
  Eigen::Matrix<double, N, 1> out = fallback;
  for (std::size_t i = 0; i < N; ++i) {
    const Json& e = (*v)[i];
    if (!e.is_number() || !range.contains(e.get<double>())) {
      problems.add(path + "/" + std::to_string(i), "expected " + range.describe(false) + ", got " + describe_value(e));
      continue;
    }
    out[static_cast<Eigen::Index>(i)] = e.get<double>();
  }
  return out;
}

}  // namespace

Eigen::Vector3d ObjectReader::vector3(const std::string& key, const Eigen::Vector3d& fallback, Range range) {
  return fixed_vector<3>(lookup(key), child_path(key), fallback, range, problems_);
}

Eigen::Vector2d ObjectReader::vector2(const std::string& key, const Eigen::Vector2d& fallback, Range range) {
  return fixed_vector<2>(lookup(key), child_path(key), fallback, range, problems_);
}

std::vector<std::string> ObjectReader::strings(const std::string& key, const std::vector<std::string>& fallback,
                                               std::size_t max_items) {
  const Json* v = lookup(key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() > max_items) {
    problems_.add(child_path(key), "expected an array of at most " + std::to_string(max_items) + " strings, got " + describe_value(*v));
    return fallback;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v->size(); ++i) {
    if ((*v)[i].is_string()) out.push_back((*v)[i].get<std::string>());
    else problems_.add(child_path(key) + "/" + std::to_string(i), "expected a string, got " + describe_value((*v)[i]));
  }
  return out;
}

ObjectReader ObjectReader::object(const std::string& key) {
  const Json* v = lookup(key);
  return ObjectReader(v, child_path(key), problems_);
}

ArrayReader ObjectReader::array(const std::string& key, std::size_t max_items) {
  const Json* v = lookup(key);
  if (v && !v->is_array()) {
    problems_.add(child_path(key), "expected an array, got " + describe_value(*v));
    v = nullptr;
  } else if (v && v->size() > max_items) {
    problems_.add(child_path(key), "expected at most " + std::to_string(max_items) + " items, got " + std::to_string(v->size()));
    v = nullptr;
  }
  return ArrayReader(v, child_path(key), problems_);
}

void ObjectReader::finish() {
  if (!node_) return;
  for (const auto& [key, value] : node_->items()) {
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string message = "unknown key";
    if (auto m = did_you_mean(key, known_)) message += " (did you mean \"" + *m + "\"?)";
    problems_.add(child_path(key), message);
  }
}

ObjectReader ArrayReader::object(std::size_t i) {
  const Json* e = node_ ? &(*node_)[i] : nullptr;
  return ObjectReader(e, path_ + "/" + std::to_string(i), problems_);
}

}  // namespace mite::scenarios
