#pragma once
// One trial of the walker in the simulator: a fresh ODE world from the scenario (physics, ground,
// obstacles), the walker at its start pose running one gait for the trial length, its state
// sampled every control interval. The state is what the learner models:
//   [forward, left, up velocity (m/s, mean over the last interval, in the start-heading frame),
//    heading (rad, relative to the start heading, unwrapped), roll, pitch (rad)].
// Summing forward velocity x interval over a trial gives its forward distance exactly.
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "robots/walker.hpp"
#include "scenarios/config/config.hpp"
#include "sim/time.hpp"

namespace mite::scenarios {

inline constexpr int kWalkerStateSize = 6;

struct WalkerTrialResult {
  Eigen::MatrixXd states;          // (intervals + 1) x kWalkerStateSize, the start first
  double forward_distance_m = 0.0; // along the start heading
  double actuation_work_j = 0.0;   // mechanical work of all joints in the trial
  sim::Time duration = 0;          // simulated time the trial took
  long long physics_steps = 0;
};

// Called after every control interval with the time since the trial started and the walker
// (for its cumulative actuator work).
using TrialSampleHook = std::function<void(sim::Time trial_time, const robots::Walker& walker)>;

// Runs the scenario's walker (base.robots.front()) for `intervals` control intervals of
// `steps_per_interval` physics steps: gait `segments[i]` during intervals
// [i x intervals_per_segment, (i + 1) x intervals_per_segment), the last one to the end.
// Throws sim::PhysicsDivergence if the world diverges.
WalkerTrialResult run_walker_trial(const ScenarioConfig& base, const std::vector<std::vector<robots::LegGait>>& segments,
                                   int intervals_per_segment, int intervals, int steps_per_interval,
                                   const TrialSampleHook& on_sample);

}  // namespace mite::scenarios
