#pragma once
// What a mission recorded while it ran, and its row of report.json (robots[].mission): the
// outcome, scored against the scenario's cards and the robot's true path (the truth is read
// here, for scoring only), and the top-down map report.html draws.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "autonomy/explore/grid_map.hpp"
#include "autonomy/explore/target_finder.hpp"
#include "scenarios/tasks/mission_config.hpp"
#include "sim/time.hpp"

namespace mite::scenarios {

// A find is correct when a card of its class lies within this distance of where the robot put it.
inline constexpr double kFindMatchRadiusM = 0.5;

struct MissionLog {
  std::string task;
  std::string end_reason;  // "home", "depleted", "duration" (still searching or returning when the run ended)
  std::optional<sim::Time> ended_at;
  std::string return_reason;  // "all targets found", "battery", "explored", or empty
  std::optional<sim::Time> return_at;
  std::optional<Eigen::Vector2d> battery_low_at_m;  // true position where the battery rule fired
  std::vector<explore::FoundCard> found;            // every confirmed card, any class
  struct Received {
    std::string from;
    int class_id = -1;
    sim::Time found_at = 0, received_at = 0;
    Eigen::Vector3d position_m{0, 0, 0};  // where the sender put it
  };
  std::vector<Received> received;  // cards the other robots shared (a swarm), in arrival order
  double distance_m = 0;            // true, travelled
  double estimated_distance_m = 0;  // as the robot measured it (its energy per metre)
  std::int64_t collisions = 0;
  double final_localisation_error_m = 0;
  std::vector<double> energy_by_category_j;  // energy::kAllCategories' order, at the mission's end
  double battery_left_j = 0;
  bool battery_limited = false;
  std::vector<Eigen::Vector2d> true_path, estimated_path;  // one point per control period
  explore::GridMap true_coverage;   // the camera's true footprint
  double estimated_coverage = 0;    // the robot's own map's coverage fraction
  std::int64_t replans = 0, control_steps = 0;
};

nlohmann::json mission_json(const MissionConfig& mission, const MissionLog& log);

// How the terminal summary and report.html word a mission row's `end` ("ended at home", "ran
// out of battery", "was still out when the run ended") and `return.reason` ("all targets
// found", "battery low", "nothing left to explore"); an unknown value is shown as it is.
std::string mission_end_text(const std::string& end);
std::string return_reason_text(const std::string& reason);

}  // namespace mite::scenarios
