#include "scenarios/sweep/sweep_runner.hpp"

#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenarios/cli/exit_codes.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/cli/progress.hpp"
#include "scenarios/sweep/expected_results.hpp"
#include "scenarios/sweep/results_log.hpp"
#include "scenarios/sweep/run_plan.hpp"
#include "scenarios/sweep/run_pool.hpp"
#include "scenarios/sweep/summary.hpp"
#include "scenarios/sweep/summary_html.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  if (in) s << in.rdbuf();
  return s.str();
}

// The last non-empty line of a run's log: the error `mite run` printed.
std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\n");
  if (end == std::string::npos) return "";
  const std::size_t start = text.rfind('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

ojson plan_json(const SweepSpec& spec, const std::vector<PlannedRun>& plan) {
  ojson axes = ojson::array();
  for (const auto& a : spec.axes) axes.push_back({{"pointer", a.pointer}, {"values", a.values}});
  ojson runs = ojson::array();
  for (const auto& r : plan) {
    ojson overrides = ojson::object();
    for (const auto& [pointer, value] : r.overrides) overrides[pointer] = value;
    runs.push_back({{"run", r.id}, {"cell", r.cell}, {"overrides", overrides}, {"seed", r.seed}});
  }
  return {{"schema", "mite.sweep_plan/1"}, {"fingerprint", sweep_fingerprint(spec)}, {"name", spec.name},
          {"source", spec.source}, {"command", spec.command.name}, {"scenario", spec.scenario_path}, {"scenario_sha256", spec.scenario_sha256},
          {"axes", axes}, {"seeds", spec.seeds}, {"metrics", spec.metrics}, {"runs", runs}};
}

std::vector<std::string> child_argv(const std::string& self, const SweepSpec& spec, const PlannedRun& run, const std::string& run_dir) {
  // --force: the sweep owns run_dir and has already put the run's log in it.
  std::vector<std::string> argv{self, spec.command.name, spec.scenario_path, "--out", run_dir};
  argv.insert(argv.end(), spec.command.extra_arguments.begin(), spec.command.extra_arguments.end());
  argv.insert(argv.end(), {"--seed", std::to_string(run.seed)});
  for (const auto& [pointer, value] : run.overrides) {
    argv.push_back("--set");
    argv.push_back(pointer + "=" + value.dump());
  }
  return argv;
}

}  // namespace

ojson result_line(const SweepSpec& spec, const PlannedRun& run, int exit_code, const std::string& run_dir) {
  ojson overrides = ojson::object();
  for (const auto& [pointer, value] : run.overrides) overrides[pointer] = value;
  ojson line = {{"run", run.id}, {"index", run.index}, {"cell", run.cell}, {"overrides", overrides}, {"seed", run.seed},
                {"exit_code", exit_code}};
  ojson metrics = ojson::object();
  if (exit_code == kExitOk) {
    const fs::path report_path = fs::path(run_dir) / spec.command.report_file;
    const std::string text = read_file(report_path);
    nlohmann::json report;
    try {
      report = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error("run " + run.id + ": cannot read " + report_path.string() + ": " + e.what());
    }
    line["status"] = "ok";
    line["trace_hash"] = report.value("trace_hash", "");
    line["sim_time_s"] = report.value("sim_time_s", 0.0);
    line["events"] = report.value("events", std::uint64_t{0});
    for (const auto& m : spec.metrics) {
      nlohmann::json value = nullptr;
      try {
        const nlohmann::json::json_pointer p(m);
        if (report.contains(p)) value = report.at(p);
      } catch (const nlohmann::json::exception&) {
      }
      metrics[m] = value;
    }
  } else {
    line["status"] = "simulation_failure";
    line["error"] = last_line(read_file(fs::path(run_dir) / "run.log"));
    line["trace_hash"] = nullptr;
    line["sim_time_s"] = nullptr;
    line["events"] = nullptr;
    for (const auto& m : spec.metrics) metrics[m] = nullptr;
  }
  line["metrics"] = metrics;
  return line;
}

SweepFolder::SweepFolder(const SweepSpec& spec, const SweepOptions& options)
    : spec_(spec),
      options_(options),
      out_(options.out_dir.empty() ? fs::path("out") / spec.name : fs::path(options.out_dir)),
      plan_(plan_runs(spec)) {
  const fs::path results_path = out_ / "results.jsonl", plan_path = out_ / "sweep.json";
  const std::string fingerprint = sweep_fingerprint(spec);
  if (!options.expect_results.empty()) expected_ = read_expected_results(options.expect_results);
  std::error_code ec;
  if (fs::exists(results_path, ec) && !options.resume)
    throw InputError({"--out " + out_.string() + ": already holds a sweep (results.jsonl); pass --resume to finish it, or choose another --out"});
  if (options.resume && fs::exists(plan_path, ec)) {
    std::string previous;
    try {
      previous = nlohmann::json::parse(read_file(plan_path)).value("fingerprint", "");
    } catch (const nlohmann::json::exception&) {
    }
    if (previous != fingerprint)
      throw InputError({"--resume: " + out_.string() + " was started by a different sweep (its sweep.json differs in scenario, axes, "
                        "seeds or metrics); choose another --out"});
  }
  fs::create_directories(out_ / "runs", ec);
  if (ec) throw std::runtime_error("cannot create " + (out_ / "runs").string() + ": " + ec.message());
  if (!fs::exists(plan_path, ec)) write_file_atomic(plan_path.string(), plan_json(spec, plan_).dump(2) + "\n");

  log_ = std::make_unique<ResultsLog>(results_path.string());
  std::map<std::string, const PlannedRun*> by_id;
  for (const auto& r : plan_) by_id[r.id] = &r;
  for (const auto& [id, line] : log_->lines())
    if (!by_id.count(id)) throw std::runtime_error(results_path.string() + ": run " + id + " is not part of this sweep");
  for (const auto& r : plan_)
    if (!log_->lines().count(r.id)) pending_.push_back(r.index);
  already_ = plan_.size() - pending_.size();
}

SweepFolder::~SweepFolder() = default;

void SweepFolder::announce(const std::string& workers) const {
  std::printf("sweep %s: %zu runs (%zu cell%s x %zu seed%s)", spec_.name.c_str(), plan_.size(), cell_count(spec_),
              cell_count(spec_) == 1 ? "" : "s", spec_.seeds.size(), spec_.seeds.size() == 1 ? "" : "s");
  if (already_) std::printf(", %zu already done", already_);
  std::printf(", %s, in %s\n", workers.c_str(), out_.string().c_str());
  std::fflush(stdout);
}

void SweepFolder::record(const ojson& line) { log_->append(line); }
std::size_t SweepFolder::finished() const { return log_->lines().size(); }

int SweepFolder::finish(const BatchOutcome& outcome, double wall_s) {
  const fs::path results_path = out_ / "results.jsonl";
  if (outcome.interrupted) {
    std::fprintf(stderr, "mite: sweep interrupted: %zu of %zu runs finished and kept in %s; `mite sweep %s --out %s --resume` runs the rest\n",
                 finished(), plan_.size(), results_path.c_str(), spec_.source.c_str(), out_.c_str());
    return outcome.signal ? 128 + outcome.signal : kExitInterrupted;
  }
  log_->rewrite_sorted();
  const ojson summary = summarise(spec_, plan_, log_->lines());
  write_file_atomic((out_ / "summary.json").string(), summary.dump(2) + "\n");
  write_file_atomic((out_ / "summary.csv").string(), summary_csv(summary));
  write_file_atomic((out_ / "summary.html").string(), summary_html(summary));

  const std::size_t ran = finished() - already_;
  std::printf("ran        %zu run%s in %.1f s wall (%.2f runs/s)\n", ran, ran == 1 ? "" : "s", wall_s, wall_s > 0 ? ran / wall_s : 0.0);
  if (outcome.simulation_failures)
    std::printf("simulation failures: %zu (recorded in results.jsonl with their error)\n", outcome.simulation_failures);
  std::printf("\n%s\n", summary_text(summary).c_str());
  std::printf("results    %s\n", results_path.c_str());
  std::printf("summary    %s, summary.csv, summary.html\n", (out_ / "summary.json").c_str());
  for (const auto& f : outcome.failures) std::fprintf(stderr, "mite: %s\n", f.c_str());
  if (!outcome.failures.empty()) {
    std::fprintf(stderr, "mite: %zu run%s could not finish; `mite sweep %s --out %s --resume` retries them\n", outcome.failures.size(),
                 outcome.failures.size() == 1 ? "" : "s", spec_.source.c_str(), out_.c_str());
    return kExitError;
  }
  if (!options_.expect_results.empty()) {
    const std::vector<std::string> differ = compare_results(expected_, log_->lines());
    if (!differ.empty()) {
      std::fprintf(stderr, "mite: the results differ from --expect-results %s (%zu problem%s):\n", options_.expect_results.c_str(),
                   differ.size(), differ.size() == 1 ? "" : "s");
      constexpr std::size_t kShown = 20;
      for (std::size_t i = 0; i < differ.size() && i < kShown; ++i) std::fprintf(stderr, "  %s\n", differ[i].c_str());
      if (differ.size() > kShown) std::fprintf(stderr, "  ... and %zu more\n", differ.size() - kShown);
      return kExitResultsDiffer;
    }
    std::printf("expected   all %zu results equal %s\n", plan_.size(), options_.expect_results.c_str());
  }
  return kExitOk;
}

BatchOutcome run_batch(const SweepSpec& spec, const std::vector<PlannedRun>& plan, const std::vector<std::size_t>& runs,
                       const std::string& out_dir, std::size_t jobs, const std::function<void(const ojson&)>& on_line,
                       const std::function<void()>& on_idle) {
  const fs::path out(out_dir);
  const std::string self = self_executable();
  BatchOutcome outcome;
  std::error_code ec;
  std::size_t next = 0;
  ChildProcesses children;
  auto record = [&](const FinishedChild& done) {
    const PlannedRun& run = plan[runs[done.tag]];
    const std::string run_dir = (out / "runs" / run.id).string();
    if (done.exit_code == kExitOk || done.exit_code == kExitSimulationFailure) {
      on_line(result_line(spec, run, done.exit_code, run_dir));
      if (done.exit_code == kExitSimulationFailure) ++outcome.simulation_failures;
    } else if (done.exit_code != kExitInterrupted && done.exit_code != 128 + SIGINT) {
      outcome.failures.push_back("run " + run.id + " failed (exit " + std::to_string(done.exit_code) + "); see " + run_dir + "/run.log");
    }
  };
  while (next < runs.size() || children.running() > 0) {
    while (!children.interrupted() && next < runs.size() && children.running() < jobs) {
      const PlannedRun& run = plan[runs[next]];
      const fs::path run_dir = out / "runs" / run.id;
      fs::remove_all(run_dir, ec);  // what a killed earlier attempt left
      fs::create_directories(run_dir, ec);
      if (ec) throw std::runtime_error("cannot create " + run_dir.string() + ": " + ec.message());
      children.start(next, child_argv(self, spec, run, run_dir.string()), (run_dir / "run.log").string());
      ++next;
    }
    auto done = children.wait_any(on_idle ? 20 : -1);
    if (on_idle) on_idle();
    if (!done) {
      if (!children.interrupted()) continue;
      children.interrupt_all();
      while (auto rest = children.wait_any_uninterruptible()) record(*rest);
      outcome.interrupted = true;
      outcome.signal = children.interrupt_signal();
      break;
    }
    record(*done);
  }
  return outcome;
}

int run_sweep(const SweepSpec& spec, const SweepOptions& options) {
#ifdef MITE_WITH_MPI
  if (launched_by_mpi()) return run_sweep_mpi(spec, options);
#else
  if (launched_by_mpi())
    throw InputError({"mite was started by mpirun, but built without MPI (cmake -DMITE_WITH_MPI=ON with OpenMPI installed); "
                      "every rank would run the whole sweep"});
#endif
  SweepFolder folder(spec, options);
  folder.announce(std::to_string(options.jobs) + (options.jobs == 1 ? " worker" : " workers"));
  const auto wall_start = std::chrono::steady_clock::now();
  ProgressLine progress(options.quiet, "runs", folder.plan().size(), folder.finished());
  progress.update(folder.finished(), 0);
  std::size_t failed = 0;
  const BatchOutcome outcome = run_batch(spec, folder.plan(), folder.pending(), folder.out_dir(), options.jobs, [&](const ojson& line) {
    folder.record(line);
    if (line.value("exit_code", 0) != 0) ++failed;
    progress.update(folder.finished(), failed);
  }, nullptr);
  progress.finish();
  return folder.finish(outcome, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
}

bool launched_by_mpi() {
  for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(size); v && std::atoi(v) > 1) return true;
  return false;
}

}  // namespace mite::scenarios
