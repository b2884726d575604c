#include "scenarios/learn/json_document.hpp"

#include <filesystem>

#include "sim/printable.hpp"

namespace mite::scenarios {

std::string read_document_file(const std::string& path) { return read_input_file(path, ""); }

Json parse_document(const std::string& text, const std::string& source) {
  Json doc = parse_input_json(text, source);  // words JSON errors as the scenario loader does
  if (!doc.is_object()) throw InputError({sim::printable(source) + ": expected a JSON object at the top level"});
  return doc;
}

void apply_pointer_override(Json& doc, const Override& o, std::vector<std::string>& problems) {
  try {
    const Json::json_pointer pointer(o.pointer);
    // Array items must exist (objects on the way are created): a typo must not grow an array.
    Json::json_pointer prefix;
    std::vector<std::string> tokens;
    for (Json::json_pointer p = pointer; !p.empty(); p.pop_back()) tokens.insert(tokens.begin(), p.back());
    const Json* node = &doc;
    for (const auto& token : tokens) {
      if (node->is_array()) {
        const bool numeric = !token.empty() && token.size() < 10 && token.find_first_not_of("0123456789") == std::string::npos;
        if (!numeric || std::stoul(token) >= node->size()) {
          problems.push_back("--set " + o.pointer + ": " + prefix.to_string() + "/" + token + " does not exist (an array of " +
                             std::to_string(node->size()) + " items)");
          return;
        }
        node = &(*node)[std::stoul(token)];
      } else if (node->is_object() && node->contains(token)) {
        node = &(*node)[token];
      } else {
        break;  // created from here on
      }
      prefix /= token;
    }
    doc[pointer] = o.value;
  } catch (const Json::exception&) {
    problems.push_back("--set " + o.pointer + ": does not name a value that can be set");
  }
}

}  // namespace mite::scenarios
