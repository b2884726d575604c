// Whole runs from Python, by the functions the CLI's commands call: load_scenario_* (validate),
// run_scenario (run), read_sweep_file + run_sweep (sweep). Results cross as JSON text; the
// package turns them into dicts.
#include <pybind11/stl.h>

#include <filesystem>

#include "bindings.hpp"
#include "scenario_input.hpp"
#include "scenarios/kitti_vo/kitti_vo_commands.hpp"
#include "scenarios/learn/learn_commands.hpp"
#include "scenarios/report/report_html.hpp"
#include "scenarios/run/runner.hpp"
#include "scenarios/sweep/run_pool.hpp"
#include "scenarios/sweep/sweep_runner.hpp"
#include "scenarios/sweep/sweep_spec.hpp"

namespace py = pybind11;

namespace mite::python {
namespace {

// `mite validate`'s facts about a valid scenario.
std::string validate(const ScenarioInput& input) {
  const scenarios::ScenarioConfig config = load_config(input);
  return nlohmann::json{{"name", config.name}, {"robots", config.robots.size()}, {"duration_s", sim::to_seconds(config.duration)},
                        {"seed", config.seed}, {"sha256", config.sha256}}
      .dump();
}

// `mite run SCENARIO --out DIR [--trace]`: report.json's content.
std::string run(const ScenarioInput& input, const std::string& out_dir, bool trace) {
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(engine_mutex());
  const scenarios::ScenarioConfig config = load_config(input);
  scenarios::RunOptions options;
  options.out_dir = out_dir;
  options.write_trace = trace || config.outputs.trace;
  options.before_commit = [](const std::string& staged_dir) { scenarios::write_report_html(staged_dir); };
  return scenarios::run_scenario(config, options).report.dump();
}

// `mite sweep SWEEP --out DIR -j JOBS [--resume] --quiet`: its exit code and the output folder
// (out/NAME when `out_dir` is empty, as in sweep_runner.cpp), whose results.jsonl holds the
// results. Each run is a `mite run` process of `mite_binary`.
std::pair<int, std::string> sweep(const std::string& path, const std::string& out_dir, std::size_t jobs, bool resume, const std::string& mite_binary) {
  const scenarios::SweepSpec spec = scenarios::read_sweep_file(
      path, {scenarios::run_command_for_sweeps(), scenarios::learn_command_for_sweeps(), scenarios::kitti_vo_command_for_sweeps()});
  scenarios::set_self_executable(mite_binary);
  py::gil_scoped_release release;
  const int code = scenarios::run_sweep(spec, scenarios::SweepOptions{out_dir, jobs, resume, /*quiet=*/true, ""});
  return {code, out_dir.empty() ? (std::filesystem::path("out") / spec.name).string() : out_dir};
}

}  // namespace

void add_run_bindings(py::module_& m) {
  m.attr("MITE_BINARY") = MITE_BINARY;
  m.def("validate", &validate, py::arg("input"));
  m.def("run", &run, py::arg("input"), py::arg("out_dir"), py::arg("trace") = false);
  m.def("sweep", &sweep, py::arg("path"), py::arg("out_dir"), py::arg("jobs"), py::arg("resume"), py::arg("mite_binary"));
}

}  // namespace mite::python
