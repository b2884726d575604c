#pragma once
// report.html of one run: a self-contained page (inline SVG and base64 images, no scripts, no
// network) built from the run folder's report.json, energy_ROBOT.csv files and frames/:
// provenance, and per robot the final pose, energy over time stacked by category, a breakdown
// per component, on-board vs offload energy per task, camera thumbnails, and navigation and
// classification results when the report has them. docs/REPORT_HTML.md lists the sections.
#include <string>

#include <nlohmann/json.hpp>

namespace mite::scenarios {

// Rebuilds RUN_DIR/report.html (written atomically). Throws InputError if RUN_DIR has no
// readable report.json.
void write_report_html(const std::string& run_dir);

// The page for `report`, reading CSVs and frames relative to `run_dir`.
std::string report_html(const nlohmann::json& report, const std::string& run_dir);

}  // namespace mite::scenarios
