#pragma once
// The runner wires a validated scenario into a run: it builds the world and robots, schedules
// the physics and state-sampling processes on one event queue, runs to the scenario's end and
// returns the report. The config is never modified; all run state lives in the runner.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "scenarios/config/config.hpp"

namespace mite::scenarios {

// The simulation itself failed (for example physics divergence). Exit code 3.
class SimulationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The run was interrupted (SIGINT, SIGTERM or SIGHUP); nothing was written.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `mite render`: run to `at`, then write one frame of `robot`'s camera (noisy, and noise-free
// beside it) instead of a report.
struct SnapshotRequest {
  sim::Time at = 0;
  std::string robot;     // empty: the first robot with a camera
  std::string png_path;  // the noisy frame; the clean one goes to <stem>-clean.png
};

struct RunOptions {
  // Where report.json (and trace.jsonl, energy_NAME.csv, ...) go; created if missing. It holds
  // this run's files only: they are staged and swapped in at the end (scenarios/run/output_dir.hpp).
  std::string out_dir;
  bool write_trace = false;
  const std::atomic<bool>* interrupt = nullptr;  // polled between events
  std::optional<SnapshotRequest> snapshot;        // set: no report, one frame instead
  // Called now and then (every few dozen physics steps) with the simulated time and the end;
  // for a progress line. It must not touch the run: the results do not depend on it.
  std::function<void(sim::Time now, sim::Time end)> on_progress;
  // Time each stage of the run by the wall clock (scenarios/run/stage_profile.hpp) into report.json's
  // "profile". The results do not depend on it.
  bool profile = false;
  // Called with the staging folder once it holds report.json and every other output, before it
  // is swapped in: for files built from them (`mite run` writes report.html there).
  std::function<void(const std::string& staged_dir)> before_commit;
};

struct RunResult {
  nlohmann::json report;
  std::string report_path;
  std::string trace_path;  // empty without a trace
  std::vector<std::string> snapshot_files;  // the PNGs a snapshot wrote
};

struct RunState;

// A run that can be advanced in steps (the Python module's Simulation): the constructor builds
// the world, robots, outputs and processes; advance_until runs every event up to a time;
// finish books the energy, builds the report and writes the outputs. Advancing to the end in
// one call or in many gives the same events in the same order, so the same bits.
class ScenarioRun {
 public:
  // `config` must outlive the run. options.snapshot must be unset (run_scenario takes it).
  ScenarioRun(const ScenarioConfig& config, const RunOptions& options);
  ~ScenarioRun();
  ScenarioRun(const ScenarioRun&) = delete;
  ScenarioRun& operator=(const ScenarioRun&) = delete;

  // Runs every event with time <= end (at most the scenario's duration). Throws
  // SimulationFailure or Interrupted; after a throw the run cannot go on. Once every task of a
  // kind that ends the run (a mission) is done, nothing more happens: the run ended there.
  void advance_until(sim::Time end);
  sim::Time now() const;
  bool ended() const;  // the duration reached, or every run-ending task done
  // The run's state, for observers (the Python module): read it between advance_until calls.
  RunState& state();
  // Runs to the scenario's duration if not there yet, then books, reports and writes. Once.
  RunResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs `config` to completion. Throws SimulationFailure, Interrupted, or std::runtime_error
// for I/O problems. Output files appear only when the run succeeded.
RunResult run_scenario(const ScenarioConfig& config, const RunOptions& options);

}  // namespace mite::scenarios
