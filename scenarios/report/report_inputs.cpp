#include "scenarios/report/report_inputs.hpp"

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <fstream>
#include <limits>
#include <sstream>

#include "scenarios/report/html_page.hpp"

namespace mite::scenarios::report_inputs {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr std::size_t kMaxPlotRows = 2000;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  if (in) s << in.rdbuf();
  return s.str();
}


// Reads a field that may be missing or of another type in a report of a newer or older schema.
const json* field(const json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}
std::string text_of(const json& object, const char* key) {
  const json* v = field(object, key);
  return v ? html::value_text(*v) : std::string("–");
}
double number_of(const json& object, const char* key) {
  const json* v = field(object, key);
  return v && v->is_number() ? v->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

const std::vector<double>* Csv::column(const std::string& name) const {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return &columns[c];
  return nullptr;
}

// The CSV at `path`, read line by line and thinned to kMaxPlotRows rows: every k-th row,
// k = ceil(rows / kMaxPlotRows), and the last, so the page and the memory to build it stay the
// same size however long the run (docs/REPORT_HTML.md).
Csv read_csv(const fs::path& path) {
  Csv csv;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return csv;
  std::ifstream counting(path, std::ios::binary);
  const auto newlines = static_cast<std::size_t>(
      std::count(std::istreambuf_iterator<char>(counting), std::istreambuf_iterator<char>(), '\n'));
  const std::size_t rows = newlines > 0 ? newlines - 1 : 0;  // after the header
  const std::size_t stride = rows > kMaxPlotRows ? (rows + kMaxPlotRows - 1) / kMaxPlotRows : 1;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return csv;
  std::stringstream head(line);
  for (std::string name; std::getline(head, name, ',');) csv.header.push_back(name);
  csv.columns.resize(csv.header.size());
  for (std::size_t index = 0; std::getline(in, line); ++index) {
    if (index % stride != 0 && index + 1 != rows) continue;
    std::stringstream row(line);
    std::string cell;
    for (std::size_t c = 0; c < csv.header.size(); ++c) {
      if (!std::getline(row, cell, ',')) cell.clear();
      char* end = nullptr;
      const double v = cell.empty() ? std::numeric_limits<double>::quiet_NaN() : std::strtod(cell.c_str(), &end);
      csv.columns[c].push_back(v);
    }
  }
  return csv;
}


}  // namespace mite::scenarios::report_inputs
