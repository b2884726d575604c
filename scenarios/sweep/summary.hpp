#pragma once
// The aggregate of a sweep: per cell (one combination of axis values, over its seeds) the
// count, mean, sample standard deviation and standard error of each numeric metric. Sums run
// in seed order, so the numbers do not depend on the order the runs finished in.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenarios/sweep/results_log.hpp"
#include "scenarios/sweep/run_plan.hpp"
#include "scenarios/sweep/sweep_spec.hpp"

namespace mite::scenarios {

// The metric names a summary aggregates: sim_time_s, then the sweep's report pointers.
std::vector<std::string> summary_metrics(const SweepSpec& spec);

// summary.json (schema mite.sweep_summary/1, docs/SWEEPS.md).
nlohmann::ordered_json summarise(const SweepSpec& spec, const std::vector<PlannedRun>& plan,
                                 const std::map<std::string, ResultLine>& results);

// summary.csv: one row per cell; axis values, run counts, then mean, std, stderr per metric.
std::string summary_csv(const nlohmann::ordered_json& summary);

// The number every run of every cell gave `metric`, if they all gave the same one (sim_time_s
// of a sweep that does not change the duration): such a metric has nothing to plot or compare.
std::optional<double> constant_metric(const nlohmann::ordered_json& summary, const std::string& metric);

// What `mite sweep` prints at the end: one row per cell with its axis values, runs ok, and the
// mean and std (the spread over the seeds) of every metric that varies, as summary.csv has
// them; metrics that do not vary get one line below the table with their value.
std::string summary_text(const nlohmann::ordered_json& summary);

}  // namespace mite::scenarios
