#pragma once
// A learn scenario: an ordinary run scenario (physics, world, exactly one walker robot with its
// prices, battery and processor, base station) plus a `learn` object saying how the walker
// learns to walk: the paper's Algorithm "On-Device Model-based RL" or the random-search baseline
// over the same gait parameters. Every key is validated with its JSON path (docs/LEARNING.md).
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "autonomy/locomote/data_filter.hpp"
#include "autonomy/locomote/gait.hpp"
#include "autonomy/locomote/rollout.hpp"
#include "energy/placement.hpp"
#include "scenarios/config/config.hpp"
#include "scenarios/learn/read_model_settings.hpp"
#include "scenarios/config/load.hpp"
#include "sim/time.hpp"

namespace mite::scenarios {

enum class LearnMethod { mbrl, random_search };

struct LearnSettings {
  LearnMethod method = LearnMethod::mbrl;
  int iterations = 5;            // MBRL iterations after the random-gait data
  int random_trials = 3;         // trials with uniform random gaits that form the initial D
  int trials_per_iteration = 1;  // trials with each distilled controller (D')
  sim::Time trial = sim::kSecond;
  sim::Time control_interval = 50 * sim::kMillisecond;  // one transition per interval
  sim::Time random_gait_hold = sim::kSecond;  // MBRL's random trials switch gait this often (<= trial)
  locomote::GaitSearchSpace search_space;
  ModelSettings model;
  bool filter_enabled = true;
  locomote::DataFilterParams filter;
  locomote::DistillParams distill;
  energy::Placement placement = energy::Placement::onboard;

  int physics_steps_per_interval(sim::Time dt) const { return static_cast<int>(control_interval / dt); }
  int transitions_per_trial() const { return static_cast<int>(trial / control_interval); }
  int intervals_per_random_gait() const { return static_cast<int>(random_gait_hold / control_interval); }
  int total_trials() const { return random_trials + iterations * trials_per_iteration; }
};

struct LearnScenario {
  ScenarioConfig base;   // the run scenario without its `learn` object
  LearnSettings learn;
  std::string sha256;    // of the effective document, `learn` included
  nlohmann::json document;
};

// Reads and validates `path` with `overrides` (--set) and `seed` (--seed) applied. Throws
// InputError listing every problem, each naming its JSON path.
LearnScenario load_learn_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                                       std::optional<std::uint64_t> seed);
// `key_patterns`, if given, collects every /learn key read (for the test that docs/LEARNING.md
// documents each one).
LearnScenario load_learn_scenario_text(const std::string& text, const std::string& source,
                                       const std::vector<std::string>& overrides, std::optional<std::uint64_t> seed,
                                       std::set<std::string>* key_patterns = nullptr);

}  // namespace mite::scenarios
