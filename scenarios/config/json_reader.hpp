#pragma once
// Validating reads of a JSON document. Every read names its JSON pointer, so a problem is
// reported as e.g. `/robots/0/mass_kg: expected a number > 0, got -1`. Problems are collected,
// not thrown, so a user sees all of them at once. Keys a reader was never asked about are
// unknown keys, refused with a did-you-mean suggestion.
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sim/problems.hpp"

namespace mite::scenarios {

using Json = nlohmann::json;

// All problems found in one document.
struct Problems {
  sim::Problems messages;  // each "<JSON pointer>: <message>", the kernel's vocabulary
  // When set, every key pattern read is recorded here (array indices as `*`), so a test can
  // check that docs/SCENARIOS.md documents each one.
  std::set<std::string>* key_patterns = nullptr;
  // The problem formatter: the path (JSON keys are user text) and the message are made printable
  // (sim/printable.hpp), so a key or name cannot inject control bytes into the terminal.
  void add(const std::string& path, const std::string& message);
  bool empty() const { return messages.empty(); }
};

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range left_open(double lo, double hi) { return {lo, hi, true, false}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  // "a number > 0", "a number in [0, 255]", "an integer in [1, 1000]", ...
  std::string describe(bool integer) const;
};

// Adds a module's own validate() messages ("field: message") under the JSON `path` of the object
// they describe, unless the reader already reported problems since `problems_before` (its
// messages name the same fields with their JSON types and ranges).
void add_field_problems(Problems& problems, const std::string& path, std::size_t problems_before,
                        const std::vector<std::string>& messages);

std::string json_pointer_escape(const std::string& key);
// A short rendering of a JSON value for messages: `-1`, `"abc"`, `an object`, `an array`.
std::string describe_value(const Json& value);
// The candidate nearest to `word` by edit distance, if near enough to be a likely typo: the
// kernel's one rule (sim/problems.hpp), for unknown keys and unknown choices alike.
using sim::did_you_mean;

class ArrayReader;

class ObjectReader {
 public:
  // `node` may be null (the object is absent: every read gives its default).
  ObjectReader(const Json* node, std::string path, Problems& problems);

  bool present() const { return node_ != nullptr; }
  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;

  double number(const std::string& key, double fallback, Range range);
  double required_number(const std::string& key, Range range);
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  // One of `allowed`; an unknown value gets a did-you-mean.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  std::string required_choice(const std::string& key, const std::vector<std::string>& allowed);
  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback, Range range = Range::any());
  Eigen::Vector2d vector2(const std::string& key, const Eigen::Vector2d& fallback, Range range = Range::any());
  // An array of at most `max_items` strings (absent -> `fallback`).
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& fallback, std::size_t max_items);

  // A child object (absent -> a reader that gives defaults). Wrong type -> a problem.
  ObjectReader object(const std::string& key);
  // A child array (absent -> empty). `max_items` bounds what a hand-written file may ask for.
  ArrayReader array(const std::string& key, std::size_t max_items);

  // Reports every key of the object that no read asked about.
  void finish();

 private:
  const Json* lookup(const std::string& key);
  std::string child_path(const std::string& key) const { return path_ + "/" + json_pointer_escape(key); }
  void record_pattern(const std::string& key) const;

  const Json* node_;
  std::string path_;
  Problems& problems_;
  std::vector<std::string> known_;
};

class ArrayReader {
 public:
  ArrayReader(const Json* node, std::string path, Problems& problems) : node_(node), path_(std::move(path)), problems_(problems) {}
  std::size_t size() const { return node_ ? node_->size() : 0; }
  // Element i as an object reader (a non-object element is a problem and reads as absent).
  ObjectReader object(std::size_t i);
  const std::string& path() const { return path_; }

 private:
  const Json* node_;
  std::string path_;
  Problems& problems_;
};

}  // namespace mite::scenarios
