#include "scenarios/sweep/sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "scenarios/config/json_reader.hpp"
#include "scenarios/config/load.hpp"
#include "sim/printable.hpp"
#include "sim/sha256.hpp"
#include "sim/strict_json.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;

Json parse_sweep_text(const std::string& path) {
  const std::string text = read_input_file(path, "sweep");
  try {
    // Deep nesting is refused as the parser meets it; duplicate keys and underflows by path.
    return sim::parse_json_strict<Json>(text, kMaxNestingDepth);
  } catch (const sim::StrictJsonError& e) {
    if (e.kind() == sim::StrictJsonError::Kind::too_deep)
      throw InputError({sim::printable(path) + ": JSON nested deeper than " + std::to_string(kMaxNestingDepth) + " levels"});
    throw InputError({sim::printable(e.what())});
  } catch (const Json::exception& e) {  // parse errors, and numbers too large for a double
    throw InputError({sim::printable(path) + ": invalid JSON: " + sim::printable(e.what())});
  }
}

// A numeric range {start, stop, step}: start, start + step, ... up to stop inclusive. Each value
// is start + i * step (not a running sum), so long ranges do not drift. Whole-number start and
// step give integers, so an integer key (e.g. a leg count) can be swept.
std::vector<Json> read_range(const Json& node, ObjectReader range, Problems& problems) {
  const std::size_t problems_before = problems.messages.size();
  const double start = range.required_number("start", Range::closed(-1e15, 1e15));
  const double stop = range.required_number("stop", Range::closed(-1e15, 1e15));
  const double step = range.required_number("step", Range::left_open(0.0, 1e15));
  range.finish();
  std::vector<Json> values;
  if (problems.messages.size() != problems_before) return values;
  if (stop < start) {
    problems.add(range.path() + "/stop", "expected a number >= start (" + describe_value(node["start"]) + "), got " +
                                             describe_value(node["stop"]));
    return values;
  }
  // The relative slack lets stop itself in despite rounding ((2 - 1) / 1e-9 is 999999999.99...).
  const double quotient = (stop - start) / step;
  const double count = std::floor(quotient + 1e-9 * std::max(1.0, quotient)) + 1;
  if (count > static_cast<double>(kMaxAxisValues)) {
    problems.add(range.path(), "gives " + std::to_string(static_cast<long long>(count)) + " values, more than the limit of " +
                                   std::to_string(kMaxAxisValues));
    return values;
  }
  const bool integers = node["start"].is_number_integer() && node["step"].is_number_integer();
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    if (integers)
      values.emplace_back(node["start"].get<std::int64_t>() + static_cast<std::int64_t>(i) * node["step"].get<std::int64_t>());
    else
      values.emplace_back(start + static_cast<double>(i) * step);
  }
  return values;
}

bool valid_pointer(const std::string& pointer) {
  try {
    Json::json_pointer p(pointer);
    return !pointer.empty();
  } catch (const Json::exception&) {
    return false;
  }
}

// Every problem the command's loader finds with `overrides` applied to the base scenario.
std::vector<std::string> scenario_problems(const SweepableCommand& command, const std::string& scenario,
                                           const std::vector<Override>& overrides) {
  try {
    command.load(scenario, overrides);
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

std::string override_text(const SweepAxis& axis, const Json& value) { return axis.pointer + "=" + value.dump(); }

}  // namespace

SweepableCommand run_command_for_sweeps() {
  return {"run", "report.json", {"--force"}, [](const std::string& path, const std::vector<Override>& overrides) {
            const ScenarioConfig config = load_scenario_file(path, LoadOptions{overrides, std::nullopt, nullptr});
            return SweepableCommand::Identity{config.sha256, config.seed};
          }};
}

SweepSpec read_sweep_file(const std::string& path, const std::vector<SweepableCommand>& commands) {
  const Json doc = parse_sweep_text(path);
  Problems problems;
  ObjectReader top(&doc, "", problems);
  if (!top.present()) throw InputError(problems.messages);
  SweepSpec spec;
  spec.source = path;
  spec.name = top.string("name", fs::path(path).stem().string());
  if (spec.name.empty() || spec.name.find_first_of("/\\") != std::string::npos)
    problems.add("/name", "expected a non-empty name without / or \\, got " + describe_value(doc["name"]));

  const bool has_scenario = top.has("scenario");
  const std::string scenario = top.string("scenario", "");
  if (!has_scenario) problems.add("/scenario", "missing required key (the base scenario file, relative to the sweep file)");
  else if (scenario.empty() && doc["scenario"].is_string()) problems.add("/scenario", "expected a non-empty file name");
  std::vector<std::string> command_names;
  for (const auto& c : commands) command_names.push_back(c.name);
  const std::string command = top.choice("command", "run", command_names);
  for (const auto& c : commands)
    if (c.name == command) spec.command = c;
  if (!spec.command.load) spec.command = commands.front();  // the problem is already listed
  const fs::path base_dir = fs::path(path).parent_path();
  spec.scenario_path = scenario.empty() ? "" : (fs::path(scenario).is_absolute() ? fs::path(scenario) : base_dir / scenario).lexically_normal().string();

  ArrayReader axes = top.array("axes", 32);
  if (top.has("axes") && doc["axes"].is_array() && doc["axes"].empty()) problems.add("/axes", "expected a non-empty array");
  std::set<std::string> pointers;
  std::vector<bool> axis_usable;  // its pointer and values are fine, so each value can be tried on the scenario
  for (std::size_t i = 0; i < axes.size(); ++i) {
    ObjectReader axis = axes.object(i);
    if (!axis.present()) {  // a placeholder keeps spec.axes[i] the file's /axes/i
      spec.axes.emplace_back();
      axis_usable.push_back(false);
      continue;
    }
    const std::size_t axis_problems_before = problems.messages.size();
    const Json& node = doc["axes"][i];
    SweepAxis a;
    const bool has_pointer = axis.has("pointer");
    a.pointer = axis.string("pointer", "");
    if (!has_pointer) axis.string("pointer", ""), problems.add(axis.path() + "/pointer", "missing required key (a JSON pointer into the scenario, e.g. \"/robots/0/mass_kg\")");
    else if (!node["pointer"].is_string()) {}  // axis.string() said so
    else if (!valid_pointer(a.pointer)) problems.add(axis.path() + "/pointer", "expected a JSON pointer such as \"/robots/0/mass_kg\", got " + describe_value(node["pointer"]));
    else if (a.pointer == "/seed") problems.add(axis.path() + "/pointer", "the seed is swept by /seeds, not by an axis");
    else if (!pointers.insert(a.pointer).second) problems.add(axis.path() + "/pointer", "\"" + a.pointer + "\" is already swept by another axis");
    const bool has_values = axis.has("values"), has_range = axis.has("range");
    if (has_values == has_range) {
      axis.array("values", kMaxAxisValues);
      axis.object("range");
      problems.add(axis.path(), has_values ? "expected either \"values\" or \"range\", not both" : "missing required key \"values\" (a list) or \"range\" ({start, stop, step})");
    } else if (has_values) {
      ArrayReader values = axis.array("values", kMaxAxisValues);
      if (node["values"].is_array() && node["values"].empty()) problems.add(values.path(), "expected a non-empty array");
      if (node["values"].is_array() && node["values"].size() <= kMaxAxisValues)
        for (const auto& v : node["values"]) a.values.push_back(v);
    } else {
      a.values = read_range(node["range"], axis.object("range"), problems);
    }
    axis.finish();
    axis_usable.push_back(problems.messages.size() == axis_problems_before && !a.values.empty());
    spec.axes.push_back(std::move(a));
  }

  if (!top.has("seeds")) top.object("seeds");  // absent: still a known key, for did-you-mean
  if (top.has("seeds")) {
    const Json& seeds = doc["seeds"];
    if (seeds.is_number_integer()) {
      const std::int64_t count = top.integer("seeds", 1, 1, static_cast<std::int64_t>(kMaxSweepRuns));
      for (std::int64_t s = 0; s < count; ++s) spec.seeds.push_back(static_cast<std::uint64_t>(s));
    } else if (seeds.is_array()) {
      top.array("seeds", kMaxSweepRuns);
      if (seeds.empty()) problems.add("/seeds", "expected a non-empty array");
      std::set<std::uint64_t> seen;
      for (std::size_t i = 0; i < seeds.size() && i <= kMaxSweepRuns; ++i) {
        const Json& s = seeds[i];
        const std::string where = "/seeds/" + std::to_string(i);
        if (s.is_number_unsigned() || (s.is_number_integer() && s.get<std::int64_t>() >= 0)) {
          const auto seed = s.get<std::uint64_t>();
          if (!seen.insert(seed).second) problems.add(where, "seed " + std::to_string(seed) + " is listed twice");
          spec.seeds.push_back(seed);
        } else {
          problems.add(where, "expected an integer in [0, 18446744073709551615], got " + describe_value(s));
        }
      }
    } else {
      // Read as an integer only to mark the key known; its own message ("an integer in ...")
      // would hide that a list is accepted too, so it is replaced by the one below.
      const std::size_t before = problems.messages.size();
      top.integer("seeds", 1, 1, static_cast<std::int64_t>(kMaxSweepRuns));
      problems.messages.resize(before);
      problems.add("/seeds", "expected a count (an integer >= 1) or a list of seeds, got " + describe_value(seeds));
    }
  }

  ArrayReader metrics = top.array("metrics", 256);
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const Json& m = doc["metrics"][i];
    const std::string where = "/metrics/" + std::to_string(i);
    if (!m.is_string() || !valid_pointer(m.get<std::string>()))
      problems.add(where, "expected a JSON pointer into report.json such as \"/robots/0/energy/total_j\", got " + describe_value(m));
    else if (m.get<std::string>() == "/wall_time_s" || m.get<std::string>() == "/realtime_factor")
      problems.add(where, "\"" + m.get<std::string>() + "\" measures the machine, not the run; sweep results must be deterministic");
    else if (std::find(spec.metrics.begin(), spec.metrics.end(), m.get<std::string>()) != spec.metrics.end())
      problems.add(where, "\"" + m.get<std::string>() + "\" is listed twice");
    else
      spec.metrics.push_back(m.get<std::string>());
  }
  top.finish();
  const bool axes_usable = std::find(axis_usable.begin(), axis_usable.end(), false) == axis_usable.end();

  // Everything is reported at once: the sweep file's own problems, then the base scenario's,
  // then each usable axis value on its own (so a bad value is named by its place in the sweep
  // file), then every combination (values that are fine alone may clash). A value is not blamed
  // for what the base scenario already gets wrong.
  std::vector<std::string> base_issues;
  if (!spec.scenario_path.empty()) base_issues = scenario_problems(spec.command, spec.scenario_path, {});
  for (const auto& p : base_issues) problems.messages.push_back("/scenario (" + spec.scenario_path + "): " + p);
  const bool base_ok = !spec.scenario_path.empty() && base_issues.empty();
  if (base_ok) {
    const SweepableCommand::Identity base = spec.command.load(spec.scenario_path, {});
    spec.scenario_sha256 = base.sha256;
    if (spec.seeds.empty()) spec.seeds.push_back(base.seed);
  }

  std::size_t runs = std::max<std::size_t>(1, spec.seeds.size());
  for (const auto& a : spec.axes) {
    runs *= std::max<std::size_t>(1, a.values.size());
    if (runs > kMaxSweepRuns) {
      problems.add("/axes", "the sweep has more than " + std::to_string(kMaxSweepRuns) + " runs (axis values x seeds)");
      break;
    }
  }
  if (runs > kMaxSweepRuns) throw InputError(problems.messages);  // too many combinations to try each

  bool values_ok = true;
  if (!spec.scenario_path.empty())
    for (std::size_t i = 0; i < spec.axes.size(); ++i) {
      if (!axis_usable[i]) continue;
      for (std::size_t k = 0; k < spec.axes[i].values.size(); ++k)
        for (const auto& p : scenario_problems(spec.command, spec.scenario_path, {Override{spec.axes[i].pointer, spec.axes[i].values[k]}})) {
          if (std::find(base_issues.begin(), base_issues.end(), p) != base_issues.end()) continue;
          values_ok = false;
          problems.messages.push_back("/axes/" + std::to_string(i) + "/values/" + std::to_string(k) + " (" +
                                      override_text(spec.axes[i], spec.axes[i].values[k]) + "): " + p);
        }
    }

  if (base_ok && values_ok && axes_usable && spec.axes.size() > 1) {
    std::vector<std::size_t> at(spec.axes.size(), 0);
    for (;;) {
      std::vector<Override> overrides;
      std::string described;
      for (std::size_t i = 0; i < spec.axes.size(); ++i) {
        overrides.push_back({spec.axes[i].pointer, spec.axes[i].values[at[i]]});
        if (i > 0) described += ' ';
        described += override_text(spec.axes[i], spec.axes[i].values[at[i]]);
      }
      for (const auto& p : scenario_problems(spec.command, spec.scenario_path, overrides)) problems.messages.push_back("/axes (" + described + "): " + p);
      std::size_t i = spec.axes.size();
      while (i-- > 0 && ++at[i] == spec.axes[i].values.size()) at[i] = 0;
      if (i == static_cast<std::size_t>(-1)) break;
    }
  }
  if (!problems.empty()) throw InputError(problems.messages);
  return spec;
}

std::string sweep_fingerprint(const SweepSpec& spec) {
  Json axes = Json::array();
  for (const auto& a : spec.axes) axes.push_back({{"pointer", a.pointer}, {"values", a.values}});
  Json identity = {{"scenario_sha256", spec.scenario_sha256}, {"axes", axes}, {"seeds", spec.seeds}, {"metrics", spec.metrics}};
  if (spec.command.name != "run") identity["command"] = spec.command.name;  // sweeps of `run` keep their fingerprints
  return sim::sha256_hex(identity.dump());
}

}  // namespace mite::scenarios
