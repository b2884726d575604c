#pragma once
// Reading what a run folder holds for report.html: fields of a report.json that may be of an
// older or newer schema (missing, or of another type), and the run's CSV files.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mite::scenarios::report_inputs {

std::string read_file(const std::filesystem::path& path);  // empty when unreadable

// The field, or null when `object` is not an object or lacks it.
const nlohmann::json* field(const nlohmann::json& object, const char* key);
std::string text_of(const nlohmann::json& object, const char* key);  // "–" when missing
double number_of(const nlohmann::json& object, const char* key);     // NaN when missing or not a number

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // NaN for empty cells
  const std::vector<double>* column(const std::string& name) const;  // null when absent
};
// A numeric CSV with a header row, thinned to at most 2000 rows; empty when missing.
Csv read_csv(const std::filesystem::path& path);

}  // namespace mite::scenarios::report_inputs
