#include "scenarios/learn/learn_scenario.hpp"

#include "scenarios/config/json_reader.hpp"
#include "scenarios/learn/json_document.hpp"
#include "scenarios/learn/read_model_settings.hpp"
#include "scenarios/config/read_robots.hpp"
#include "sim/sha256.hpp"

namespace mite::scenarios {
namespace {

constexpr const char* kLearnKey = "learn";

void read_search_space(ObjectReader o, locomote::GaitSearchSpace& s) {
  s.search_phases = o.boolean("search_phases", s.search_phases);
  const Range any = Range::any();
  s.min_frequency_hz = o.number("min_frequency_hz", s.min_frequency_hz, Range::positive());
  s.max_frequency_hz = o.number("max_frequency_hz", s.max_frequency_hz, Range::positive());
  s.min_swing_amplitude_rad = o.number("min_swing_amplitude_rad", s.min_swing_amplitude_rad, Range::non_negative());
  s.max_swing_amplitude_rad = o.number("max_swing_amplitude_rad", s.max_swing_amplitude_rad, Range::non_negative());
  s.min_lift_amplitude_rad = o.number("min_lift_amplitude_rad", s.min_lift_amplitude_rad, Range::non_negative());
  s.max_lift_amplitude_rad = o.number("max_lift_amplitude_rad", s.max_lift_amplitude_rad, Range::non_negative());
  s.min_swing_offset_rad = o.number("min_swing_offset_rad", s.min_swing_offset_rad, any);
  s.max_swing_offset_rad = o.number("max_swing_offset_rad", s.max_swing_offset_rad, any);
  s.min_lift_offset_rad = o.number("min_lift_offset_rad", s.min_lift_offset_rad, any);
  s.max_lift_offset_rad = o.number("max_lift_offset_rad", s.max_lift_offset_rad, any);
  s.min_lift_lead_rad = o.number("min_lift_lead_rad", s.min_lift_lead_rad, any);
  s.max_lift_lead_rad = o.number("max_lift_lead_rad", s.max_lift_lead_rad, any);
  s.min_phase_rad = o.number("min_phase_rad", s.min_phase_rad, any);
  s.max_phase_rad = o.number("max_phase_rad", s.max_phase_rad, any);
  o.finish();
}

LearnSettings read_learn(ObjectReader learn, sim::Time dt, int legs, Problems& problems) {
  LearnSettings s;
  const std::string path = learn.path();
  if (!learn.present()) problems.add(path, "required: the learn object (docs/LEARNING.md)");
  s.method = learn.choice("method", "mbrl", {"mbrl", "random_search"}) == "random_search" ? LearnMethod::random_search
                                                                                          : LearnMethod::mbrl;
  s.iterations = static_cast<int>(learn.integer("iterations", s.iterations, 1, 1000));
  s.random_trials = static_cast<int>(learn.integer("random_trials", s.random_trials, 1, 1000));
  s.trials_per_iteration = static_cast<int>(learn.integer("trials_per_iteration", s.trials_per_iteration, 1, 100));
  const double trial_s = learn.number("trial_s", 1.0, Range::left_open(0.0, 3600.0));
  const double interval_s = learn.number("control_interval_s", 0.05, Range::left_open(0.0, 3600.0));
  const double hold_s = learn.number("random_gait_hold_s", trial_s, Range::left_open(0.0, 3600.0));
  if (trial_s > 0.0) s.trial = sim::from_seconds(trial_s);
  if (interval_s > 0.0) s.control_interval = sim::from_seconds(interval_s);
  s.random_gait_hold = hold_s > 0.0 ? sim::from_seconds(hold_s) : s.trial;

  s.search_space.legs = legs;
  const std::size_t space_before = problems.messages.size();
  ObjectReader space = learn.object("search_space");
  read_search_space(space, s.search_space);
  add_field_problems(problems, space.path(), space_before, s.search_space.validate());

  s.model = read_model_settings(learn.object("model"), ModelKind::gp, problems);

  ObjectReader filter = learn.object("filter");
  s.filter_enabled = filter.boolean("enabled", s.filter_enabled);
  s.filter.subset_size = static_cast<int>(filter.integer("subset_size", 200, 1, 1000000));
  s.filter.max_iterations = static_cast<int>(filter.integer("max_iterations", s.filter.max_iterations, 1, 100000));
  s.filter.standardise = filter.boolean("standardise", s.filter.standardise);
  filter.finish();

  ObjectReader distill = learn.object("distill");
  s.distill.evaluations = static_cast<int>(distill.integer("evaluations", s.distill.evaluations, 1, 10000));
  const bool has_horizon = distill.has("horizon");
  s.distill.horizon = static_cast<int>(distill.integer("horizon", 1, 1, 100000));
  s.distill.search.initial_points =
      static_cast<int>(distill.integer("initial_points", s.distill.search.initial_points, 1, 1000));
  s.distill.search.random_candidates =
      static_cast<int>(distill.integer("random_candidates", s.distill.search.random_candidates, 1, 1000000));
  s.distill.search.local_candidates =
      static_cast<int>(distill.integer("local_candidates", s.distill.search.local_candidates, 0, 1000000));
  distill.finish();

  s.placement = learn.choice("placement", "onboard", {"onboard", "offload"}) == "offload" ? energy::Placement::offload
                                                                                        : energy::Placement::onboard;
  learn.finish();

  // Cross-checks against the physics and the data the run will collect.
  {
    if (s.control_interval < dt || s.control_interval % dt != 0)
      problems.add(path + "/control_interval_s", "expected a whole number (>= 1) of physics steps of " +
                                                     sim::format_number(sim::to_seconds(dt)) + " s, got " +
                                                     sim::format_number(interval_s));
    else if (s.trial < s.control_interval)
      problems.add(path + "/trial_s", "expected at least one control interval (" + sim::format_number(interval_s) +
                                          " s), got " + sim::format_number(trial_s));
    else if (s.random_gait_hold < s.control_interval || s.random_gait_hold % s.control_interval != 0 ||
             s.random_gait_hold > s.trial)
      problems.add(path + "/random_gait_hold_s", "expected a whole number of control intervals (" +
                                                     sim::format_number(interval_s) + " s) up to trial_s (" +
                                                     sim::format_number(trial_s) + " s), got " +
                                                     sim::format_number(hold_s));
  }
  if (!has_horizon) s.distill.horizon = std::max(1, s.transitions_per_trial());
  const long long collected = static_cast<long long>(s.total_trials()) * s.transitions_per_trial();
  if (s.method == LearnMethod::mbrl && s.filter_enabled && s.transitions_per_trial() >= 1 &&
      s.filter.subset_size > collected)
    problems.add(path + "/filter/subset_size", "expected at most the " + std::to_string(collected) +
                                                   " transitions this run collects (" + std::to_string(s.total_trials()) +
                                                   " trials x " + std::to_string(s.transitions_per_trial()) +
                                                   "), got " + std::to_string(s.filter.subset_size));
  if (!s.filter_enabled) s.filter.subset_size = 1000000000;  // never reached: no filtering
  return s;
}

// From the document, so it is reported even when the robot's own keys have problems.
void check_one_walker(const Json& doc, Problems& problems) {
  const Json* robots = doc.contains("robots") ? &doc["robots"] : nullptr;
  if (!robots || !robots->is_array()) return;  // the run-scenario loader reports it
  if (robots->size() != 1) {
    problems.add("/robots", "a learn scenario has exactly one robot (the walker that learns), got " +
                                std::to_string(robots->size()));
    return;
  }
  const Json& robot = robots->front();
  if (robot.is_object() && robot.contains("kind") && robot["kind"] != "walker")
    problems.add("/robots/0/kind", "a learn scenario's robot must be a walker, got " + describe_value(robot["kind"]));
}

// The physics step, for the cross-checks, when the run-scenario part did not load.
sim::Time physics_dt(const Json& doc, const ScenarioConfig* base) {
  if (base) return base->physics.dt;
  const Json* physics = doc.contains("physics") ? &doc["physics"] : nullptr;
  if (physics && physics->is_object() && physics->contains("dt_s") && (*physics)["dt_s"].is_number()) {
    const double dt = (*physics)["dt_s"].get<double>();
    if (dt > 0.0 && dt <= 0.1) return sim::from_seconds(dt);
  }
  return sim::WorldParams{}.dt;
}

}  // namespace

LearnScenario load_learn_scenario_text(const std::string& text, const std::string& source,
                                       const std::vector<std::string>& overrides, std::optional<std::uint64_t> seed,
                                       std::set<std::string>* key_patterns) {
  Json doc = parse_document(text, source);

  std::vector<std::string> override_problems;
  LoadOptions options;
  options.seed = seed;
  for (const auto& argument : overrides) {
    try {
      apply_pointer_override(doc, parse_override(argument), override_problems);
    } catch (const InputError& e) {
      for (const auto& p : e.problems()) override_problems.push_back(p);
    }
  }
  if (!override_problems.empty()) throw InputError(override_problems);

  const Json learn_json = doc.contains(kLearnKey) ? doc[kLearnKey] : Json();
  doc.erase(kLearnKey);

  Problems problems;
  // A learn run lasts as long as its trials and learning take; the run loader still wants a
  // duration, so it gets a placeholder that never reaches the output.
  if (doc.contains("duration_s"))
    problems.add("/duration_s", "not used by a learn scenario (it runs until learning ends): remove it");
  doc["duration_s"] = 1.0;
  std::optional<ScenarioConfig> base;
  try {
    base = load_scenario_text(doc.dump(), source, options);
  } catch (const InputError& e) {
    problems.messages = e.problems();
  }
  check_one_walker(doc, problems);
  problems.key_patterns = key_patterns;
  const bool learn_is_object = learn_json.is_object();
  if (!learn_json.is_null() && !learn_is_object)
    problems.add("/learn", "expected an object, got " + describe_value(learn_json));
  ObjectReader learn(learn_is_object ? &learn_json : nullptr, "/learn", problems);
  const int legs = base && base->robots.size() == 1 ? base->robots.front().walker.legs : robots::WalkerParams{}.legs;
  LearnSettings settings = read_learn(learn, physics_dt(doc, base ? &*base : nullptr), legs, problems);
  if (!problems.empty()) throw InputError(problems.messages);

  LearnScenario scenario{std::move(*base), settings, "", Json()};
  scenario.document = scenario.base.document;
  scenario.document.erase("duration_s");
  scenario.document[kLearnKey] = learn_json;
  scenario.sha256 = sim::sha256_hex(scenario.document.dump());
  return scenario;
}

LearnScenario load_learn_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                                       std::optional<std::uint64_t> seed) {
  const std::string text = read_document_file(path);
  return load_learn_scenario_text(text, path, overrides, seed);
}

}  // namespace mite::scenarios
