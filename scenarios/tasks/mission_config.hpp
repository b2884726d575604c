#pragma once
// The keys of a `mission` task (/robots/N/tasks/M, kind "mission"; docs/SCENARIOS.md): what the
// robot searches for, where its home and its arena are, what it knows of the map, how it
// decides and when it turns back. Read and checked here; run by tasks/mission.cpp.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenarios/config/config.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

// What the robot's controllers act on: its own estimate (IMU propagation corrected by each
// visual-odometry pose when it arrives), or the true state (an oracle baseline).
enum class StateSource { estimate, truth };
// How the estimator takes a visual-odometry pose: as an absolute pose (position and attitude
// reset to VO's), or as the displacement since the previous delivered pose, anchored to the
// estimate and rotated by the gyroscope's attitude (autonomy/estimate/state_estimator.hpp says why).
enum class PoseCorrection { absolute, displacement };
// The state estimator's keys (a mission's estimator/*, an estimator task's own) and what the
// robot's kind adds: a ground robot's estimate is held to the floor (mission_geometry.hpp).
struct EstimatorSettings {
  StateSource state_source = StateSource::estimate;
  double buffer_s = 5.0;
  double velocity_gain = 0.5;
  double height_gain = 0.2;  // altimeter readings (height_gain, height_velocity_gain)
  double height_velocity_gain = 0.02;
  PoseCorrection poses = PoseCorrection::absolute;
  bool ground_robot = false;  // a rig or a walker
};
// Reads buffer_s, velocity_gain, height_gain, height_velocity_gain and poses from `keys`.
void read_estimator_keys(ObjectReader& keys, EstimatorSettings& settings);
// What the robot knows of the obstacles: a prior map of the walls and obstacles, or nothing
// but the contacts it bumps into.
enum class MapMode { known, bump };

// A card of the scenario, as the report scores the finds against it (never seen by the policy).
struct MissionCard {
  std::string name;
  Eigen::Vector3d position_m{0, 0, 0};
  int label = -1;
};

struct MissionConfig {
  std::vector<std::string> target_names;  // /targets: class names of the classifier's dataset
  std::vector<int> targets;               // their class ids (resolved against the robot's classify task)
  std::vector<std::string> class_names;   // the dataset's classes, by id
  MapMode map = MapMode::known;
  Eigen::Vector2d arena_min_m{0, 0}, arena_max_m{1, 1};
  double cell_m = 0.1;
  Eigen::Vector2d home_m{0, 0};
  double home_tolerance_m = 0.15;
  double speed_m_s = 0.2;
  double goal_tolerance_m = 0.1;
  double clearance_m = 0.1;        // known obstacles are inflated by this much
  double card_width_m = 0.12;      // the cards' printed width, as the robot knows it
  double card_height_m = 0.0;      // and height: > 0 takes a card's distance from its box height
  double camera_range_m = 2.0;     // the coverage map's footprint reaches this far
  int frames_to_confirm = 3;
  double min_confidence = 0.6;
  double merge_radius_m = 0.3;
  double return_margin = 0.3;
  double min_energy_per_m_j = 0.0;
  int min_cluster_cells = 3;
  double min_goal_distance_m = 0.3;  // frontier cells nearer than this are not goals
  double inspect_m = 0.0;            // look at a new sighting from this far in front of it (0: never)
  double back_off_m = 0.1;         // map "bump": how far the robot backs off after a contact
  double bump_radius_m = 0.1;      // and how much of the map ahead it marks blocked
  // A swarm (/swarm): send each find to the other robots through the base station, and explore
  // strip `sector` of `sectors` equal strips of the arena along x first.
  bool share_finds = false;
  int sector = 0, sectors = 1;
  EstimatorSettings estimator;  // /estimator, and state_source and the robot's kind
  // From the rest of the scenario: the robot's camera (coverage footprint, card bearing), the
  // obstacles (map "known"), the cards (scoring only).
  int camera_width = 0, camera_height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<sim::ObstacleSpec> obstacles;
  std::vector<MissionCard> cards;
};

struct TaskReadContext;

// Reads the mission's keys of task object `task` (the targets are resolved later, by
// link_mission, once the robot's other tasks are read).
MissionConfig read_mission(ObjectReader& task, TaskReadContext& context);
// Checks the mission against the robot's other tasks and devices: the targets are classes of
// the classify task's dataset, an estimate needs visual odometry and an IMU, the mission runs
// on board, and the robot takes the mission's commands ("control": "mission"). `path` is the mission task's JSON pointer.
void link_mission(TaskConfig& mission, const RobotConfig& robot, const std::string& path, Problems& problems);

}  // namespace mite::scenarios
