#pragma once
// The in-world half of the paper's Algorithm "On-Device Model-based RL" for the walker:
//   D from random gaits (simulated trials) -> train model on D -> distill a gait by Bayesian
//   optimisation on the model -> collect D' with that gait in the simulator -> aggregate ->
//   filter (k-means) -> train again ...
// or, as the baseline, random search over the same gait parameters with as many trials.
// Simulated time is real: trials take their length, learning takes its compute (or radio) time.
// Every trial's actuation and gait generation, and every filtering, training and distillation
// op, is priced by energy/ and booked on the robot's account.
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/nn/safetensors.hpp"

#include "autonomy/locomote/gait.hpp"
#include "autonomy/locomote/op_counts.hpp"
#include "energy/account.hpp"
#include "scenarios/learn/learn_scenario.hpp"

namespace mite::scenarios {

struct LearnTrialRecord {
  int trial = 0;      // 0-based over the run
  int iteration = 0;  // 0: the random gaits of the initial D
  Eigen::VectorXd gait;  // GaitSearchSpace vector (the first one if the trial switched gaits)
  int gait_segments = 1;  // random trials of MBRL may switch gait (random_gait_hold_s)
  double forward_distance_m = 0.0;
  double actuation_work_j = 0.0;
  double start_s = 0.0;  // simulated time the trial started
};

struct LearnIterationRecord {
  int iteration = 0;
  int trials = 0;
  double mean_forward_distance_m = 0.0;  // of this iteration's trials
  double best_forward_distance_m = 0.0;
  double best_so_far_m = 0.0;            // best trial of the run up to here
  std::optional<double> predicted_forward_distance_m;  // the distilled gait's return on the model
  long long transitions_received = 0;  // D' the model saw for the first time
  long long transitions_aggregated = 0;
  long long transitions_stored = 0;    // what the model was trained on (after filtering)
  bool filtered = false;
  locomote::OpCounts filter_ops, training_ops, distill_ops;
  double learn_energy_j = 0.0;        // what the robot paid for this iteration's learning
  double onboard_estimate_j = 0.0;    // the two placements' costs to the robot, both computed
  double offload_estimate_j = 0.0;
  double base_station_energy_j = 0.0;  // when offloaded
  double learn_latency_s = 0.0;
  double energy_so_far_j = 0.0;       // robot's total at the end of the iteration
  double sim_time_s = 0.0;            // at the end of the iteration
};

struct LearnRunResult {
  double initial_gait_distance_m = 0.0;  // the scenario's own gait, one reference trial (not charged)
  std::vector<LearnTrialRecord> trials;
  std::vector<LearnIterationRecord> iterations;
  int best_trial = 0;
  locomote::GaitParameters best_gait;
  double best_distance_m = 0.0;  // over the trials that held one gait throughout
  nlohmann::json model;  // the last trained model (JSON, see learn_model_json.hpp); null for random search
  std::optional<nn::SafetensorsFile> model_weights;  // the last MLP ensemble's weights (model.safetensors)
  energy::EnergyAccount account{energy::CostModel{}};  // the robot's, once the run starts
  sim::Time end_time = 0;
  std::optional<double> depleted_at_s;  // learning stopped: the battery ran out
  long long physics_steps = 0;
};

// A progress line ("iteration 2/5 ..."), for the terminal only.
using LearnProgress = std::function<void(const std::string&)>;

// Throws SimulationFailure if the physics diverges in a trial.
LearnRunResult run_learning(const LearnScenario& scenario, const LearnProgress& progress);

}  // namespace mite::scenarios
