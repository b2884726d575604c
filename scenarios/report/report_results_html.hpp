#pragma once
// The result sections of report.html: robots[].navigation and robots[].classification. Fields a
// later schema adds appear without a code change: scalars in a table, arrays of 2- or 3-number
// points in a plot, numeric matrices as tables; a confusion matrix names its classes.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace mite::scenarios {

// The robot's `key` section under an <h3>`title`</h3>, with the camera path seen from above
// from the trajectory CSVs it names; empty when the report has no such section.
std::string results_section(const nlohmann::json& robot, const std::filesystem::path& run_dir, const char* key, const std::string& title);

}  // namespace mite::scenarios
