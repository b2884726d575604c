#include "scenarios/sweep/expected_results.hpp"

#include "scenarios/config/load.hpp"

namespace mite::scenarios {
namespace {

using ojson = nlohmann::ordered_json;

// The same content whatever the order of its keys (a recorded file may have been rewritten by a tool).
bool same_content(const ojson& a, const ojson& b) { return nlohmann::json::parse(a.dump()) == nlohmann::json::parse(b.dump()); }

// "trace_hash 1a2b... (recorded 3c4d...)" for each top-level field that differs; metrics by pointer.
std::string differences(const ojson& expected, const ojson& actual) {
  std::vector<std::string> fields{"trace_hash"};
  for (const auto& [key, value] : expected.items())
    if (key != "trace_hash" && key != "metrics") fields.push_back(key);
  for (const auto& [key, value] : actual.items())
    if (!expected.contains(key) && key != "metrics") fields.push_back(key);
  std::string out;
  auto add = [&out](const std::string& name, const ojson* now, const ojson* then) {
    out += (out.empty() ? "" : ", ") + name + " " + (now ? now->dump() : "absent") + " (recorded " + (then ? then->dump() : "absent") + ")";
  };
  auto lookup = [](const ojson& o, const std::string& key) -> const ojson* { return o.contains(key) ? &o[key] : nullptr; };
  for (const auto& f : fields) {
    const ojson *now = lookup(actual, f), *then = lookup(expected, f);
    if (!now || !then || !same_content(*now, *then)) add(f, now, then);
  }
  const ojson none = ojson::object();
  const ojson& m_now = actual.contains("metrics") ? actual["metrics"] : none;
  const ojson& m_then = expected.contains("metrics") ? expected["metrics"] : none;
  for (const auto& [key, value] : m_then.items())
    if (!m_now.contains(key) || !same_content(m_now[key], value)) add(key, m_now.contains(key) ? &m_now[key] : nullptr, &value);
  for (const auto& [key, value] : m_now.items())
    if (!m_then.contains(key)) add(key, &value, nullptr);
  return out;
}

}  // namespace

std::map<std::string, ojson> read_expected_results(const std::string& path) {
  const std::string text = read_input_file(path, "results (JSON lines)");
  std::map<std::string, ojson> out;
  std::size_t start = 0, line_number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line_number;
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_number);
    ojson value;
    try {
      value = ojson::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw InputError({where + ": invalid JSON: " + e.what()});
    }
    if (!value.is_object() || !value.contains("run") || !value["run"].is_string())
      throw InputError({where + ": expected a result line of results.jsonl (an object with a string \"run\")"});
    const std::string id = value["run"].get<std::string>();
    if (!out.emplace(id, std::move(value)).second) throw InputError({where + ": run " + id + " appears twice"});
  }
  if (out.empty()) throw InputError({path + ": no result lines"});
  return out;
}

std::vector<std::string> compare_results(const std::map<std::string, ojson>& expected, const std::map<std::string, ResultLine>& actual) {
  std::vector<std::string> out;
  for (const auto& [id, line] : actual) {
    const auto it = expected.find(id);
    if (it == expected.end()) out.push_back("run " + id + ": not in the recorded results");
    else if (!same_content(it->second, line.value)) out.push_back("run " + id + ": " + differences(it->second, line.value));
  }
  for (const auto& [id, line] : expected)
    if (!actual.count(id)) out.push_back("run " + id + ": recorded, but not a run of this sweep");
  return out;
}

}  // namespace mite::scenarios
