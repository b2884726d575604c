#include "scenarios/config/load.hpp"

#include <cmath>
#include <filesystem>

#include "scenarios/config/input_files.hpp"
#include "scenarios/config/json_reader.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/config/read_energy.hpp"
#include "scenarios/config/read_tasks.hpp"
#include "scenarios/config/read_camera.hpp"
#include "scenarios/config/read_duration.hpp"
#include "scenarios/config/read_outputs.hpp"
#include "scenarios/config/read_robots.hpp"
#include "scenarios/config/read_world.hpp"
#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"
#include "sim/sha256.hpp"
#include "sim/strict_json.hpp"

namespace mite::scenarios {
namespace {

constexpr std::size_t kMaxRobots = 10000;

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

// Line and column (1-based) of byte `offset` in `text`.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// Well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
bool is_valid_utf8(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t extra;
    std::uint32_t code;
    if (c < 0x80) { ++i; continue; }
    if (c >= 0xC2 && c <= 0xDF) { extra = 1; code = c & 0x1Fu; }
    else if (c >= 0xE0 && c <= 0xEF) { extra = 2; code = c & 0x0Fu; }
    else if (c >= 0xF0 && c <= 0xF4) { extra = 3; code = c & 0x07u; }
    else return false;
    if (i + extra >= text.size()) return false;
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d & 0xC0u) != 0x80u) return false;
      code = (code << 6) | (d & 0x3Fu);
    }
    if ((extra == 2 && code < 0x800) || (extra == 3 && (code < 0x10000 || code > 0x10FFFF)) || (code >= 0xD800 && code <= 0xDFFF))
      return false;
    i += extra + 1;
  }
  return true;
}

// Rejects nesting deeper than kMaxNestingDepth before the parser recurses into it.
std::optional<std::size_t> too_deep_at(const std::string& text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '{' || c == '[') {
      if (++depth > kMaxNestingDepth) return i;
    } else if (c == '}' || c == ']') --depth;
  }
  return std::nullopt;
}

}  // namespace

Json parse_input_json(const std::string& text, const std::string& source) {
  if (auto at = too_deep_at(text)) {
    const auto [line, column] = line_column(text, *at);
    throw InputError({source + ":" + std::to_string(line) + ":" + std::to_string(column) +
                      ": JSON nested deeper than " + std::to_string(kMaxNestingDepth) + " levels"});
  }
  try {
    return sim::parse_json_strict<Json>(text, kMaxNestingDepth);
  } catch (const sim::StrictJsonError& e) {  // a duplicate key or an underflow: named by its path
    throw InputError({sim::printable(e.what())});
  } catch (const Json::parse_error& e) {
    const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, column] = line_column(text, offset);
    std::string what = e.what();
    // nlohmann's message repeats its own position; keep the part after "parse error".
    if (auto p = what.find(": syntax error"); p != std::string::npos) what = what.substr(p + 2);
    throw InputError({sim::printable(source) + ":" + std::to_string(line) + ":" + std::to_string(column) + ": malformed JSON: " +
                      sim::printable(what)});
  } catch (const Json::exception& e) {  // e.g. a number too large for a double: no position is known
    throw InputError({sim::printable(source) + ": malformed JSON: " + sim::printable(e.what())});
  }
}

namespace {

// Applies one --set. Missing objects on the way are created (a key the file leaves out still
// has its default, and may be set); array indices must exist.
void apply_override(Json& doc, const Override& o, std::vector<std::string>& problems) {
  Json::json_pointer pointer;
  try {
    pointer = Json::json_pointer(o.pointer);
  } catch (const Json::exception&) {
    problems.push_back("--set " + o.pointer + ": not a valid JSON pointer");
    return;
  }
  if (pointer.empty()) {
    problems.push_back("--set " + o.pointer + ": cannot replace the whole scenario");
    return;
  }
  std::vector<std::string> tokens;
  for (Json::json_pointer p = pointer; !p.empty(); p.pop_back()) tokens.insert(tokens.begin(), p.back());
  Json* node = &doc;
  std::string path;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& token = tokens[i];
    const bool last = i + 1 == tokens.size();
    if (node->is_array()) {
      const bool numeric = !token.empty() && token.size() < 10 && token.find_first_not_of("0123456789") == std::string::npos;
      const std::size_t index = numeric ? std::stoul(token) : 0;
      if (!numeric || index >= node->size()) {
        problems.push_back("--set " + o.pointer + ": " + path + "/" + token + " does not exist (" + (path.empty() ? "/" : path) +
                           " is an array of " + std::to_string(node->size()) + " items)");
        return;
      }
      node = &(*node)[index];
    } else if (node->is_object()) {
      if (!node->contains(token)) (*node)[token] = last ? o.value : Json::object();
      node = &(*node)[token];
    } else {
      problems.push_back("--set " + o.pointer + ": " + (path.empty() ? "/" : path) + " is " + describe_value(*node) +
                         ", not an object or array");
      return;
    }
    path.append(1, '/').append(json_pointer_escape(token));
  }
  *node = o.value;
}

ScenarioConfig build_config(const Json& doc, InputFiles& files, Problems& problems) {
  ScenarioConfig c;
  ObjectReader root(&doc, "", problems);
  c.name = root.string("name", "scenario");
  if (!usable_in_file_names(c.name)) problems.add("/name", file_name_problem(c.name));
  c.seed = root.unsigned_integer("seed", 0);
  c.duration = read_duration(root, "duration_s", 0.0, Range::left_open(0.0, 1e7), true);

  read_world(root, c, files, problems);

  ArrayReader robots = root.array("robots", kMaxRobots);
  LoadedClassifiers classifiers;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    ObjectReader r = robots.object(i);
    RobotConfig robot;
    const std::size_t problems_before_kind = problems.messages.size();
    robot.kind = r.required_choice("kind", {"body", "walker", "quadrotor", "rig"});
    const bool kind_known = problems.messages.size() == problems_before_kind;
    robot.name = r.string("name", "robot" + std::to_string(i));
    if (!usable_in_file_names(robot.name)) problems.add(r.path() + "/name", file_name_problem(robot.name));
    if (r.present() && !kind_known) {
      // Without its kind, the robot's other keys cannot be judged: a quadrotor's "command" is
      // not an unknown key of a body. The kind's problem is reported alone.
      c.robots.push_back(robot);
      continue;
    }
    const auto kind = robots::kind_from_name(robot.kind);  // nullopt for "body"
    if (robot.kind != "body") robot.control = read_control(r);
    const robots::DeviceParams devices = robots::default_devices(kind.value_or(robots::RobotKind::rig));
    if (robot.kind == "body") {
      robot.body.name = robot.name;
      robot.body.shape = read_shape(r.object("shape"));
      robot.body.mass_kg = r.number("mass_kg", 1.0, Range::left_open(0.0, 1e6));
      robot.body.pose = read_pose(r);
      robot.body.linear_velocity = r.vector3("linear_velocity_m_s", Eigen::Vector3d::Zero(), Range::closed(-1e4, 1e4));
      robot.body.angular_velocity = r.vector3("angular_velocity_rad_s", Eigen::Vector3d::Zero(), Range::closed(-1e4, 1e4));
      robot.body.surface = read_surface(r.object("surface"), sim::Surface{});
    } else if (robot.kind == "walker") {
      robot.walker = read_walker(r, robot.name, problems);
      if (c.physics.solver_iterations < robots::kWalkerMinSolverIterations)
        problems.add("/physics/solver_iterations", "a walker (/robots/" + std::to_string(i) + ") needs at least " +
                     std::to_string(robots::kWalkerMinSolverIterations) + " solver iterations (docs/ROBOTS.md), got " +
                     std::to_string(c.physics.solver_iterations));
      if (robot.walker.motor_gain_per_s * sim::to_seconds(c.physics.dt) > 1.0)
        problems.add(r.path() + "/walker/motor_gain_per_s", "motor gain x physics dt must be <= 1 (the position loop would overshoot every step)");
    } else if (robot.kind == "quadrotor") {
      robot.quadrotor = read_quadrotor(r, robot.name, problems, robot.control);
    } else {
      robot.rig = read_rig(r, robot.name, problems, robot.control);
    }
    // The drive train's efficiency is the kind's (docs/ROBOTS.md); a plain body keeps energy/'s neutral 1.
    energy::CostModel kind_prices;
    if (robot.kind != "body") kind_prices.actuator_efficiency = devices.actuator_efficiency;
    robot.prices = read_prices(r.object("prices"), problems, kind_prices);
    if (robot.kind == "body" || r.has("battery")) robot.battery = read_battery(r.object("battery"), problems);
    else robot.battery = energy::BatteryParams{devices.battery_capacity_j};
    robot.processor = read_processor(r.object("processor"), robot.kind == "body" ? default_robot_processor() : devices.processor,
                                     problems);
    robot.radio = read_radio(r.object("radio"), problems);
    robot.imu = read_imu(r.object("imu"), robot.kind == "walker" || robot.kind == "quadrotor", problems);
    robot.altimeter = read_altimeter(r.object("altimeter"), problems);
    robot.camera = read_camera(r.object("camera"), devices.camera, problems);
    robot.tasks = read_tasks(r.array("tasks", 1000), robot.camera, files, classifiers, c, problems);
    for (std::size_t t = 0; t < robot.tasks.size(); ++t)
      if (robot.tasks[t].visual_odometry && robot.tasks[t].visual_odometry->scale_source == ScaleSource::imu && !robot.imu)
        problems.add(r.path() + "/tasks/" + std::to_string(t) + "/scale_source",
                     "\"imu\" needs the robot's IMU, and this robot has none (set " + r.path() + "/imu/enabled to true)");
    r.finish();
    link_tasks(robot, r.path(), problems);
    c.robots.push_back(robot);
  }
  for (std::size_t i = 0; i < c.robots.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (c.robots[i].name == c.robots[j].name)
        problems.add("/robots/" + std::to_string(i) + "/name", "duplicate robot name \"" + c.robots[i].name + "\" (also /robots/" + std::to_string(j) + ")");

  for (std::size_t i = 0; i < c.robots.size(); ++i)
    for (std::size_t j = 0; j < c.robots[i].tasks.size(); ++j)
      for (std::size_t k = 0; k < j; ++k)
        if (c.robots[i].tasks[j].name == c.robots[i].tasks[k].name)
          problems.add("/robots/" + std::to_string(i) + "/tasks/" + std::to_string(j) + "/name",
                       "duplicate task name \"" + c.robots[i].tasks[j].name + "\"");
  c.base_station = read_base_station(root.object("base_station"), c.shared_channel, problems);

  c.outputs = read_outputs(root.object("outputs"), c.name);

  root.finish();
  return c;
}

}  // namespace

InputError::InputError(std::vector<std::string> problems) : std::runtime_error(join_lines(problems)), problems_(std::move(problems)) {}

Override parse_override(const std::string& argument) {
  const auto eq = argument.find('=');
  if (argument.empty() || argument[0] != '/' || eq == std::string::npos)
    throw InputError({"--set " + argument + ": expected /json/pointer=value, e.g. --set /robots/0/mass_kg=0.5"});
  Override o;
  o.pointer = argument.substr(0, eq);
  const std::string text = argument.substr(eq + 1);
  try {
    // The parser itself refuses JSON strings that are not UTF-8. Deep nesting is refused as it
    // is met, like in a file: copying such a value into the scenario recurses once per level.
    o.value = sim::parse_json_strict<Json>(text, kMaxNestingDepth);
  } catch (const sim::StrictJsonError& e) {
    const std::string where = e.kind() == sim::StrictJsonError::Kind::too_deep ? " is "
                              : e.pointer().empty()                             ? ": "
                                                                                : "'s " + sim::printable(e.pointer()) + ": ";
    throw InputError({"--set " + sim::printable(o.pointer) + ": the value" + where + sim::printable(e.problem())});
  } catch (const Json::exception&) {
    if (!is_valid_utf8(text)) throw InputError({"--set " + o.pointer + ": the value is not valid UTF-8"});
    o.value = text;
  }
  return o;
}

ScenarioConfig load_scenario_text(const std::string& text, const std::string& source, const LoadOptions& options) {
  Json doc = parse_input_json(text, source);
  if (!doc.is_object()) throw InputError({source + ": expected a JSON object at the top level, got " + describe_value(doc)});
  std::vector<std::string> override_problems;
  for (const auto& o : options.overrides) apply_override(doc, o, override_problems);
  if (options.seed) doc["seed"] = *options.seed;
  if (!override_problems.empty()) throw InputError(override_problems);

  Problems problems;
  problems.key_patterns = options.key_patterns;
  const std::string base_dir = std::filesystem::path(source).parent_path().string();
  InputFiles files(base_dir.empty() ? "." : base_dir);
  ScenarioConfig config = build_config(doc, files, problems);
  if (!problems.empty()) throw InputError(problems.messages);
  config.document = doc;
  config.sha256 = sim::sha256_hex(doc.dump());
  config.source = source;
  config.input_files = files.records();
  return config;
}

std::string read_input_file(const std::string& path, const std::string& what) {
  std::string text;
  try {
    text = sim::read_file_bounded(path, kMaxScenarioBytes);
  } catch (const sim::BadInputFile& e) {
    throw InputError({e.what()});
  }
  if (text.empty())
    throw InputError({sim::printable(path) + ": empty file, expected a " + (what.empty() ? "" : what + " ") + "JSON object"});
  return text;
}

ScenarioConfig load_scenario_file(const std::string& path, const LoadOptions& options) {
  return load_scenario_text(read_input_file(path, "scenario"), path, options);
}

}  // namespace mite::scenarios
