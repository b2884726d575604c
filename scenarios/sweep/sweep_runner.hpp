#pragma once
// Runs a sweep: every planned run not yet in OUT/results.jsonl, up to `jobs` at a time as
// separate `mite run` processes in OUT/runs/ID/, appending one result line per finished run;
// then the aggregate (summary.json, summary.csv, summary.html). Layout: docs/SWEEPS.md.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenarios/sweep/results_log.hpp"
#include "scenarios/sweep/run_plan.hpp"
#include "scenarios/sweep/sweep_spec.hpp"

namespace mite::scenarios {

struct SweepOptions {
  std::string out_dir;  // empty: out/NAME
  std::size_t jobs = 1;  // per process (per MPI rank)
  bool resume = false;  // finish a sweep already started in out_dir
  bool quiet = false;   // no progress line
  std::string expect_results;  // a recorded results.jsonl the results must equal (exit 4 if not); empty: none
};

// Returns the exit code: 0 when every run finished (a simulation failure is a finished run,
// recorded as such), 1 when some run could not finish, 4 when the results differ from
// options.expect_results, 130 when interrupted (finished runs kept).
// Throws InputError (exit 2) before running anything if the output folder does not fit.
// Started by mpirun (more than one rank), the runs are shared out across the ranks.
int run_sweep(const SweepSpec& spec, const SweepOptions& options);

// The line results.jsonl gets for a run that ended with `exit_code` (0 or 3) in `run_dir`.
// The content never includes wall-clock time.
nlohmann::ordered_json result_line(const SweepSpec& spec, const PlannedRun& run, int exit_code, const std::string& run_dir);

// The pieces run_sweep is made of, shared with the MPI driver (mpi_sweep.cpp).

struct BatchOutcome {
  bool interrupted = false;
  int signal = 0;  // the signal that interrupted it, when known: the exit code is 128 + signal
  std::size_t simulation_failures = 0;
  std::vector<std::string> failures;  // runs that could not finish, with where to look
};

// The output folder of a sweep: checks it fits (no foreign or finished sweep unless --resume),
// writes sweep.json, opens results.jsonl and knows what is still to run.
class SweepFolder {
 public:
  SweepFolder(const SweepSpec& spec, const SweepOptions& options);
  ~SweepFolder();
  const std::vector<PlannedRun>& plan() const { return plan_; }
  const std::vector<std::size_t>& pending() const { return pending_; }  // plan indices, in plan order
  std::string out_dir() const { return out_.string(); }
  void announce(const std::string& workers) const;  // the first line on stdout
  void record(const nlohmann::ordered_json& line);   // appends a finished run
  std::size_t finished() const;
  // Interrupted: says how to resume and returns 130. Else writes the summaries and returns 0, or
  // 1 after failures, or 4 when the results differ from options.expect_results.
  int finish(const BatchOutcome& outcome, double wall_s);

 private:
  const SweepSpec& spec_;
  SweepOptions options_;
  std::filesystem::path out_;
  std::vector<PlannedRun> plan_;
  std::unique_ptr<ResultsLog> log_;
  std::vector<std::size_t> pending_;
  std::size_t already_ = 0;
  std::map<std::string, nlohmann::ordered_json> expected_;  // options.expect_results, read before anything runs
};

// Runs plan[i] for every i in `runs`, up to `jobs` processes at a time, passing each finished
// run's line to `on_line`. `on_idle`, if set, is called at least every 20 ms while waiting.
BatchOutcome run_batch(const SweepSpec& spec, const std::vector<PlannedRun>& plan, const std::vector<std::size_t>& runs,
                       const std::string& out_dir, std::size_t jobs, const std::function<void(const nlohmann::ordered_json&)>& on_line,
                       const std::function<void()>& on_idle);

// True when mpirun (or srun) started this process as one of several ranks.
bool launched_by_mpi();
#ifdef MITE_WITH_MPI
int run_sweep_mpi(const SweepSpec& spec, const SweepOptions& options);  // mpi_sweep.cpp
#endif

}  // namespace mite::scenarios
