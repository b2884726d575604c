#pragma once
// report.json of a run (docs/REPORT.md), built from the run state once the loop has ended: the
// run's identity, and per robot its final pose, energy by category and component, battery,
// task tallies, camera, and each task kind's rows (its report section).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "scenarios/run/run_state.hpp"

namespace mite::scenarios {

// robots[index] of the report; each task's row comes from its kind (Task::report), which may
// write its own files through `outputs`.
nlohmann::json robot_json(const RunState& run, std::size_t index, TaskOutputs& outputs);

// The whole report, around the robots' rows; `end` is the simulated end, `wall_s` the run's
// wall-clock time.
nlohmann::json run_report(const RunState& run, nlohmann::json robots, sim::Time end, double wall_s);

// The JSON pointer of the first number in `value` that is NaN or infinite, if any: a run whose
// results are not finite failed, and must not leave a report that looks like a result.
std::optional<std::string> first_non_finite(const nlohmann::json& value, const std::string& path);

}  // namespace mite::scenarios
