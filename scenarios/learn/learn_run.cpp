#include "scenarios/learn/learn_run.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "autonomy/locomote/mbrl.hpp"
#include "autonomy/locomote/mlp_dynamics.hpp"
#include "autonomy/locomote/model_trainer.hpp"
#include "energy/placement.hpp"
#include "scenarios/learn/learn_model_json.hpp"
#include "scenarios/learn/walker_gait.hpp"
#include "scenarios/learn/walker_trial.hpp"
#include "scenarios/run/runner.hpp"
#include "sim/random.hpp"

namespace mite::scenarios {
namespace {

constexpr std::int64_t kBitsPerValue = 32;  // transitions and gait parameters go over the air as fp32

double joules(energy::Femtojoules fj) { return static_cast<double>(fj) / static_cast<double>(energy::kFemtojoulesPerJoule); }

// Row k's action is the gait of the segment interval k fell in.
locomote::Transitions transitions_of(const Eigen::MatrixXd& states, const std::vector<Eigen::VectorXd>& segments,
                                     int intervals_per_segment) {
  const Eigen::Index n = states.rows() - 1;
  locomote::Transitions t;
  t.states = states.topRows(n);
  t.next_states = states.bottomRows(n);
  t.actions.resize(n, segments.front().size());
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto segment = std::min(static_cast<std::size_t>(k / std::max(1, intervals_per_segment)), segments.size() - 1);
    t.actions.row(k) = segments[segment].transpose();
  }
  return t;
}

// The run's clock, energy account and the robot's resources, shared by trials and learning.
class LearningRobot {
 public:
  LearningRobot(const LearnScenario& scenario, LearnRunResult& result)
      : scenario_(scenario), robot_(scenario.base.robots.front()), result_(result) {
    result_.account = robot_.battery ? energy::EnergyAccount(robot_.prices, *robot_.battery) : energy::EnergyAccount(robot_.prices);
    const auto& prices = robot_.prices;
    if (prices.idle_power_w > 0.0) result_.account.set_draw(0, energy::Category::idle, "base", prices.idle_power_w);
  }

  bool depleted() const { return result_.account.depleted(); }
  sim::Time now() const { return now_; }

  // One simulated trial of the gait `segments` (each held `intervals_per_segment`), charged as it goes.
  WalkerTrialResult trial(const std::vector<locomote::GaitParameters>& segments, int intervals_per_segment) {
    const LearnSettings& s = scenario_.learn;
    const int steps = s.physics_steps_per_interval(scenario_.base.physics.dt);
    const locomote::OpCounts per_step = gait_ops_per_step(segments.front().legs());
    std::map<std::string, energy::Femtojoules> charged;
    const sim::Time start = now_;
    const TrialSampleHook hook = [&](sim::Time t, const robots::Walker& walker) {
      for (const auto& w : walker.actuator_work()) {
        const energy::Femtojoules total = energy::femtojoules_from_joules(w.work_j);
        energy::Femtojoules& done = charged[w.component];
        if (total > done)
          result_.account.charge(start + t, energy::Usage{energy::Category::actuation, w.component,
                                                          energy::Unit::mechanical_femtojoule, total - done});
        done = std::max(done, total);
      }
      locomote::OpCounts interval_ops;
      interval_ops.multiply_accumulates = per_step.multiply_accumulates * static_cast<std::uint64_t>(steps);
      interval_ops.elementwise = per_step.elementwise * static_cast<std::uint64_t>(steps);
      result_.account.charge(start + t, energy::compute_usages("gait", interval_ops.ops()));
    };
    set_trial_draws(start, true);
    WalkerTrialResult r = run(segments, intervals_per_segment, hook);
    now_ += r.duration;
    set_trial_draws(now_, false);
    result_.physics_steps += r.physics_steps;
    return r;
  }

  // The reference trial of the scenario's own gait: simulated, but not part of learning.
  double reference_distance() {
    const LearnSettings& s = scenario_.learn;
    try {
      return run_walker_trial(scenario_.base, {robot_.walker.gait}, s.transitions_per_trial(), s.transitions_per_trial(),
                              s.physics_steps_per_interval(scenario_.base.physics.dt), {})
          .forward_distance_m;
    } catch (const sim::PhysicsDivergence& e) {
      throw SimulationFailure(std::string("reference trial of the scenario's gait: ") + e.what());
    }
  }

  // Pays for one learning step of `ops` (having received `new_transitions` since the last one),
  // on board or offloaded, and advances the clock by its latency.
  void pay_for_learning(const locomote::OpCounts& ops, long long new_transitions, Eigen::Index controller_size,
                        Eigen::Index row_width, LearnIterationRecord& record) {
    energy::TaskWork work;
    work.compute = ops.ops();
    work.input_bits = new_transitions * row_width * kBitsPerValue;
    work.output_bits = controller_size * kBitsPerValue;
    const energy::PlacementEstimates e = energy::estimate_placements(
        "learn", work, result_.account, robot_.processor, robot_.radio, scenario_.base.base_station);
    record.onboard_estimate_j = joules(e.onboard.energy);
    record.offload_estimate_j = joules(e.offload.energy);
    const energy::Femtojoules before = result_.account.ledger().total();
    const sim::Time started = now_;
    if (scenario_.learn.placement == energy::Placement::onboard) {
      result_.account.charge(now_, e.onboard.usages);
      now_ += e.onboard.latency;
    } else {
      result_.account.charge(now_, e.offload.uplink);
      now_ += e.offload.uplink_time + e.offload.remote_compute_time;
      result_.account.charge(now_, e.offload.downlink);
      now_ += e.offload.downlink_time;
      record.base_station_energy_j = joules(e.offload.base_station_energy);
    }
    record.learn_energy_j = joules(result_.account.ledger().total() - before);
    record.learn_latency_s = sim::to_seconds(now_ - started);
  }

  void close_iteration(LearnIterationRecord& record) {
    result_.account.advance(now_);
    record.energy_so_far_j = joules(result_.account.ledger().total());
    record.sim_time_s = sim::to_seconds(now_);
  }

 private:
  // The IMU and the actuators' static draw are on while the robot walks, off while it learns.
  void set_trial_draws(sim::Time at, bool on) {
    if (robot_.imu && robot_.imu->power_w > 0.0)
      result_.account.set_draw(at, energy::Category::sensing, "imu", on ? robot_.imu->power_w : 0.0);
    if (robot_.prices.actuator_static_power_w > 0.0)
      for (int leg = 0; leg < robot_.walker.legs; ++leg)
        for (const char* joint : {"swing", "lift"})
          result_.account.set_draw(at, energy::Category::actuation, "leg" + std::to_string(leg) + "/" + joint,
                                   on ? robot_.prices.actuator_static_power_w : 0.0);
  }

  WalkerTrialResult run(const std::vector<locomote::GaitParameters>& segments, int intervals_per_segment,
                        const TrialSampleHook& hook) {
    const LearnSettings& s = scenario_.learn;
    std::vector<std::vector<robots::LegGait>> legs;
    for (const auto& gait : segments) legs.push_back(leg_gaits(gait));
    try {
      return run_walker_trial(scenario_.base, legs, intervals_per_segment, s.transitions_per_trial(),
                              s.physics_steps_per_interval(scenario_.base.physics.dt), hook);
    } catch (const sim::PhysicsDivergence& e) {
      throw SimulationFailure(std::string("learning trial at ") + std::to_string(sim::to_seconds(now_)) + " s: " + e.what());
    }
  }

  const LearnScenario& scenario_;
  const RobotConfig& robot_;
  LearnRunResult& result_;
  sim::Time now_ = 0;
};

}  // namespace

LearnRunResult run_learning(const LearnScenario& scenario, const LearnProgress& progress) {
  const LearnSettings& s = scenario.learn;
  const RobotConfig& robot_config = scenario.base.robots.front();
  const std::string stream = "robot/" + robot_config.name + "/learn";
  const locomote::GaitSearchSpace& space = s.search_space;
  const locomote::Box bounds = space.bounds();
  const double interval_s = sim::to_seconds(s.control_interval);

  LearnRunResult result;
  LearningRobot robot(scenario, result);
  result.initial_gait_distance_m = robot.reference_distance();
  result.best_distance_m = -std::numeric_limits<double>::infinity();

  sim::RandomStream random_gaits(scenario.base.seed, stream + "/random_gaits");
  std::optional<locomote::ModelBasedLearner> learner;
  const locomote::ModelTrainer trainer = model_trainer(s.model);
  const auto make_policy = [](const Eigen::VectorXd& parameters) {
    return locomote::Policy([parameters](const Eigen::VectorXd&, int) { return parameters; });
  };
  const locomote::TransitionReward reward = [interval_s](const Eigen::VectorXd&, const Eigen::VectorXd&,
                                                         const Eigen::VectorXd& next) { return next(0) * interval_s; };

  int trial_index = 0;
  // `next_gaits` gives the gait segments of one trial, each held `intervals_per_segment`.
  auto run_trials = [&](int iteration, int count, int intervals_per_segment,
                        const std::function<std::vector<Eigen::VectorXd>()>& next_gaits, LearnIterationRecord& record) {
    double sum = 0.0;
    record.best_forward_distance_m = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < count && !robot.depleted(); ++k) {
      const std::vector<Eigen::VectorXd> vectors = next_gaits();
      std::vector<locomote::GaitParameters> gaits;
      for (const auto& v : vectors) gaits.push_back(space.from_vector(v));
      LearnTrialRecord trial{trial_index, iteration, vectors.front(), static_cast<int>(vectors.size()), 0.0, 0.0,
                             sim::to_seconds(robot.now())};
      const WalkerTrialResult r = robot.trial(gaits, intervals_per_segment);
      trial.forward_distance_m = r.forward_distance_m;
      trial.actuation_work_j = r.actuation_work_j;
      result.trials.push_back(trial);
      if (vectors.size() == 1 && r.forward_distance_m > result.best_distance_m) {
        result.best_distance_m = r.forward_distance_m;
        result.best_gait = gaits.front();
        result.best_trial = trial_index;
      }
      sum += r.forward_distance_m;
      record.best_forward_distance_m = std::max(record.best_forward_distance_m, r.forward_distance_m);
      ++record.trials;
      ++trial_index;
      if (s.method == LearnMethod::mbrl) {
        const locomote::Transitions data = transitions_of(r.states, vectors, intervals_per_segment);
        if (!learner) {
          learner.emplace(locomote::MbrlParams{s.filter, s.distill}, trainer, make_policy, reward,
                          Eigen::MatrixXd(r.states.topRows(1)), bounds,
                          sim::RandomStream(scenario.base.seed, stream));
        }
        learner->add_transitions(data);
        record.transitions_received += data.size();
      }
    }
    record.mean_forward_distance_m = record.trials > 0 ? sum / record.trials : 0.0;
    record.best_so_far_m = result.best_distance_m;
  };
  auto report_progress = [&](const LearnIterationRecord& r) {
    if (!progress) return;
    char line[160];
    std::snprintf(line, sizeof line, "learn: iteration %d/%d  trials %d  best %.4f m  energy %.4g J  sim %.1f s",
                  r.iteration, s.iterations, trial_index, result.best_distance_m, r.energy_so_far_j, r.sim_time_s);
    progress(line);
  };

  // Iteration 0: D from random gaits.
  LearnIterationRecord initial;
  const int intervals = s.transitions_per_trial();
  const int hold = s.method == LearnMethod::mbrl ? s.intervals_per_random_gait() : intervals;
  const int segments = (intervals + hold - 1) / hold;
  run_trials(0, s.random_trials, hold, [&] {
    std::vector<Eigen::VectorXd> gaits;
    for (int i = 0; i < segments; ++i) gaits.push_back(bounds.sample(random_gaits));
    return gaits;
  }, initial);
  if (learner) {
    initial.transitions_aggregated = learner->stored().size();
    initial.transitions_stored = learner->stored().size();
  }
  robot.close_iteration(initial);
  result.iterations.push_back(initial);
  report_progress(initial);

  for (int iteration = 1; iteration <= s.iterations && !robot.depleted(); ++iteration) {
    LearnIterationRecord record;
    record.iteration = iteration;
    if (s.method == LearnMethod::mbrl) {
      if (!learner) break;
      const long long received = result.iterations.back().transitions_received;
      const locomote::MbrlIterationReport learned = learner->learn();
      result.model = learn_model_json(*learner->model(), s, learner->stored());
      if (const auto* mlp = dynamic_cast<const locomote::MlpDynamicsEnsemble*>(learner->model()))
        result.model_weights = mlp->to_safetensors();
      record.transitions_aggregated = learned.transitions_aggregated;
      record.transitions_stored = learned.transitions_stored;
      record.filtered = learned.filtered;
      record.filter_ops = learned.filter_ops;
      record.training_ops = learned.training_ops;
      record.distill_ops = learned.distill_ops;
      record.predicted_forward_distance_m = learned.predicted_return;
      const Eigen::Index row_width = 2 * kWalkerStateSize + bounds.dimensions();
      robot.pay_for_learning(learned.filter_ops + learned.training_ops + learned.distill_ops, received,
                             learned.controller.size(), row_width, record);
      const Eigen::VectorXd controller = learned.controller;
      LearnIterationRecord collected;
      run_trials(iteration, s.trials_per_iteration, intervals, [&] { return std::vector<Eigen::VectorXd>{controller}; },
                 collected);
      record.trials = collected.trials;
      record.mean_forward_distance_m = collected.mean_forward_distance_m;
      record.best_forward_distance_m = collected.best_forward_distance_m;
      record.best_so_far_m = collected.best_so_far_m;
      record.transitions_received = collected.transitions_received;
    } else {
      run_trials(iteration, s.trials_per_iteration, intervals,
                 [&] { return std::vector<Eigen::VectorXd>{bounds.sample(random_gaits)}; }, record);
    }
    robot.close_iteration(record);
    result.iterations.push_back(record);
    report_progress(record);
  }
  result.end_time = robot.now();
  result.account.advance(result.end_time);
  if (result.account.depleted_at()) result.depleted_at_s = sim::to_seconds(*result.account.depleted_at());
  return result;
}

}  // namespace mite::scenarios
