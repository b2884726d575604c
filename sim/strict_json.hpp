#pragma once
// Strict JSON parsing for every JSON input mite reads (scenarios, sweeps, --set values, training
// configs, safetensors headers and their metadata): nlohmann's parser, through a SAX handler
// that builds the same document and refuses, by JSON pointer, what the plain parser accepts
// silently:
//   - a key twice in one object (the plain parser keeps the last value);
//   - a number whose literal is not zero but reads as 0 (underflow, e.g. 1e-400): overflow
//     (1e400) is already refused by the parser;
//   - nesting deeper than a limit (refused as it is met, before anything recurses into it).
//
// A template over the JSON type with no include of nlohmann: it lives in sim/ beside the other
// input utilities (bounded_file.hpp) and adds no dependency to sim/ or to the layers using it.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mite::sim {

// A well-formed document that is refused: `pointer` names the value ("" for the root).
class StrictJsonError : public std::runtime_error {
 public:
  enum class Kind { duplicate_key, underflow, too_deep };
  StrictJsonError(Kind kind, std::string pointer, std::string problem)
      : std::runtime_error((pointer.empty() ? std::string("/") : pointer) + ": " + problem),
        kind_(kind), pointer_(std::move(pointer)), problem_(std::move(problem)) {}
  Kind kind() const { return kind_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& problem() const { return problem_; }

 private:
  Kind kind_;
  std::string pointer_;
  std::string problem_;
};

inline constexpr int kDefaultMaxJsonDepth = 64;

// nlohmann's message for a malformed document without the text it quotes ("last read: '...'",
// "parsing '...'") and without its own position: for JSON inside a file named by a scenario
// (a safetensors header), whose bytes a message must not echo. "syntax error while parsing
// object key - invalid literal", "number overflow".
inline std::string json_error_summary(const std::string& what) {
  std::string out = what;
  if (auto p = out.find("] "); out.rfind("[json.exception.", 0) == 0 && p != std::string::npos) out = out.substr(p + 2);
  if (out.rfind("parse error", 0) == 0)
    if (auto p = out.find(": "); p != std::string::npos) out = out.substr(p + 2);
  for (const char* quoting : {"; last read:", " parsing '", ": '"})
    if (auto p = out.find(quoting); p != std::string::npos) out = out.substr(0, p);
  return out;
}

// SAX handler for Json::sax_parse; the document is in `root` after a successful parse.
template <typename Json>
class StrictJsonBuilder {
 public:
  using number_integer_t = typename Json::number_integer_t;
  using number_unsigned_t = typename Json::number_unsigned_t;
  using number_float_t = typename Json::number_float_t;
  using string_t = typename Json::string_t;
  using binary_t = typename Json::binary_t;

  explicit StrictJsonBuilder(Json& root, int max_depth = kDefaultMaxJsonDepth) : root_(root), max_depth_(max_depth) {}

  bool null() { return insert(Json(nullptr)); }
  bool boolean(bool v) { return insert(Json(v)); }
  bool number_integer(number_integer_t v) { return insert(Json(v)); }
  bool number_unsigned(number_unsigned_t v) { return insert(Json(v)); }
  bool number_float(number_float_t v, const string_t& literal) {
    if (v == 0 && nonzero_mantissa(literal)) {
      std::string shown(literal.begin(), literal.end());
      if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
      throw StrictJsonError(StrictJsonError::Kind::underflow, pointer(), shown + " is too small for a double: it would read as 0 (underflow)");
    }
    return insert(Json(v));
  }
  bool string(string_t& v) { return insert(Json(std::move(v))); }
  bool binary(binary_t& v) { return insert(Json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(Json::value_t::object); }
  bool key(string_t& k) {
    Frame& top = frames_.back();
    if (top.node->contains(k)) {
      top.key = k;
      throw StrictJsonError(StrictJsonError::Kind::duplicate_key, pointer(), "duplicate key (this object already has it; the last value would silently win)");
    }
    top.key = std::move(k);
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(Json::value_t::array); }
  bool end_array() { return close(); }
  // Keeps the parser's own exception type (parse_error, out_of_range) for the caller to report.
  template <typename Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& e) {
    throw e;
  }

 private:
  struct Frame {
    Json* node;
    string_t key;  // the member being read, when node is an object
  };

  static bool nonzero_mantissa(const string_t& literal) {
    for (const char c : literal) {
      if (c == 'e' || c == 'E') return false;
      if (c >= '1' && c <= '9') return true;
    }
    return false;
  }

  // JSON pointer of the value being read.
  std::string pointer() const {
    std::string out;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool last = i + 1 == frames_.size();
      out.push_back('/');
      if (f.node->is_array()) {
        // A child container was appended already; a scalar not yet.
        out.append(std::to_string(last ? f.node->size() : f.node->size() - 1));
        continue;
      }
      for (const char c : f.key) {
        if (c == '~') out.append("~0");
        else if (c == '/') out.append("~1");
        else out.push_back(c);
      }
    }
    return out;
  }

  // Adds a value where the parser is; returns where it went.
  Json* place(Json&& value) {
    if (frames_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Json& top = *frames_.back().node;
    if (top.is_array()) {
      top.push_back(std::move(value));
      return &top.back();
    }
    Json& slot = top[frames_.back().key];
    slot = std::move(value);
    return &slot;
  }
  bool insert(Json&& value) {
    place(std::move(value));
    return true;
  }

  bool open(typename Json::value_t type) {
    if (static_cast<int>(frames_.size()) >= max_depth_)
      throw StrictJsonError(StrictJsonError::Kind::too_deep, pointer(), "nested deeper than " + std::to_string(max_depth_) + " levels");
    Json* node = place(Json(type));
    frames_.push_back({node, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  Json& root_;
  int max_depth_;
  std::vector<Frame> frames_;
};

// Parses `text` (a string, or a [first, last) pair of iterators) strictly, as above. Throws the
// parser's exceptions for malformed text and StrictJsonError for a refused document.
template <typename Json, typename Text>
Json parse_json_strict(const Text& text, int max_depth = kDefaultMaxJsonDepth) {
  Json root;
  StrictJsonBuilder<Json> builder(root, max_depth);
  Json::sax_parse(text, &builder);
  return root;
}
template <typename Json, typename Iterator>
Json parse_json_strict(Iterator first, Iterator last, int max_depth = kDefaultMaxJsonDepth) {
  Json root;
  StrictJsonBuilder<Json> builder(root, max_depth);
  Json::sax_parse(first, last, &builder);
  return root;
}

}  // namespace mite::sim
