#include "scenarios/report/report_results_html.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "scenarios/report/html_page.hpp"
#include "scenarios/report/report_inputs.hpp"
#include "scenarios/report/svg_plots.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace report_inputs;  // the run folder's fields and CSVs

std::string row_cell(const std::string& s) { return html::escape(s); }

// Sections whose schema later issues define (robots[].navigation, robots[].classification):
// scalars become a table, arrays of 2- or 3-number points a trajectory plot, numeric matrices a table.
bool is_points(const json& v) {
  if (!v.is_array() || v.size() < 2) return false;
  for (const auto& p : v)
    if (!p.is_array() || p.size() < 2 || p.size() > 3 || !p[0].is_number() || !p[1].is_number()) return false;
  return true;
}
bool is_matrix(const json& v) {
  if (!v.is_array() || v.empty() || v.size() > 100 || !v[0].is_array()) return false;
  for (const auto& r : v) {
    if (!r.is_array() || r.size() != v[0].size() || r.size() > 100) return false;
    for (const auto& x : r)
      if (!x.is_number()) return false;
  }
  return true;
}

// A confusion matrix [true][predicted] with its classes named on both axes (numbers when the
// report has no names), each cell shaded by its share of the largest count.
std::string confusion_table(const std::string& path, const json& matrix, const json* classes) {
  auto name = [classes](std::size_t i) {
    return classes && classes->is_array() && i < classes->size() && (*classes)[i].is_string() ? (*classes)[i].get<std::string>()
                                                                                              : std::to_string(i);
  };
  double largest = 0;
  for (const auto& r : matrix)
    for (const auto& x : r) largest = std::max(largest, x.get<double>());
  std::string out = "<h4><code>" + html::escape(path) + "</code>: rows are the true class, columns the predicted class</h4>\n"
                    "<div class=\"wide\"><table class=\"confusion\"><thead><tr><th>true \\ predicted</th>";
  for (std::size_t c = 0; c < matrix[0].size(); ++c) out += "<th>" + html::escape(name(c)) + "</th>";
  out += "</tr></thead><tbody>\n";
  for (std::size_t r = 0; r < matrix.size(); ++r) {
    out += "<tr><th>" + html::escape(name(r)) + "</th>";
    for (std::size_t c = 0; c < matrix[r].size(); ++c) {
      const double v = matrix[r][c].get<double>();
      const double share = largest > 0 ? v / largest : 0;
      out += "<td class=\"num\"" + (v > 0 ? " style=\"background:rgba(31,119,180," + html::number(0.1 + 0.6 * share, 3) + ")\"" : std::string()) +
             ">" + (r == c ? "<b>" + html::number(v) + "</b>" : html::number(v)) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

void collect(const std::string& path, const json& v, std::vector<std::vector<std::string>>& scalars, std::vector<svg::Series>& tracks,
             std::string& matrices) {
  // A square numeric matrix (a confusion matrix) is a table even when it is 2x2 or 3x3, which
  // would also read as two or three points; trajectories have many more points than coordinates.
  const bool square_matrix = is_matrix(v) && v.size() == v[0].size();
  if (is_points(v) && !square_matrix) {
    svg::Series s{path, {}, {}, {}};
    for (const auto& p : v) s.x.push_back(p[0].get<double>()), s.y.push_back(p[1].get<double>());
    tracks.push_back(std::move(s));
  } else if (is_matrix(v)) {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t r = 0; r < v.size(); ++r) {
      std::vector<std::string> row{std::to_string(r)};
      for (const auto& x : v[r]) row.push_back(html::number(x.get<double>()));
      rows.push_back(row);
    }
    std::vector<std::string> header{""};
    for (std::size_t c = 0; c < v[0].size(); ++c) header.push_back(std::to_string(c));
    matrices += "<h4><code>" + html::escape(path) + "</code></h4>\n" + html::table(header, rows);
  } else if (v.is_object()) {
    const json* confusion = field(v, "confusion");
    const bool named_confusion = confusion && is_matrix(*confusion);
    for (const auto& [k, child] : v.items()) {
      const std::string child_path = path.empty() ? k : path + "/" + k;
      if (named_confusion && k == "confusion") matrices += confusion_table(child_path, child, field(v, "classes"));
      else if (!(named_confusion && k == "classes")) collect(child_path, child, scalars, tracks, matrices);  // the matrix names them
    }
  } else if (v.is_array()) {
    bool all_scalar = v.size() <= 16;
    for (const auto& x : v) all_scalar = all_scalar && !x.is_structured();
    if (all_scalar) scalars.push_back({row_cell(path), row_cell(html::value_text(v))});
    else if (v.size() <= 50)
      for (std::size_t i = 0; i < v.size(); ++i) {
        // Per-task rows are named by their task, other elements by their index.
        const json* task = field(v[i], "task");
        const std::string step = task && task->is_string() ? task->get<std::string>() : std::to_string(i);
        collect(path.empty() ? step : path + "/" + step, v[i], scalars, tracks, matrices);
      }
    else scalars.push_back({row_cell(path), row_cell("an array of " + std::to_string(v.size()) + " items")});
  } else {
    scalars.push_back({row_cell(path), row_cell(html::value_text(v))});
  }
}

// A trajectory CSV (robots[].navigation[].trajectory_csv, docs/REPORT.md): the camera's path
// seen from above, in world axes (z is up, so world x and y are the ground plane): the truth,
// the raw estimate (placed by the true first camera pose), and the estimate after the similarity
// alignment the ATE is computed with. A CSV without world columns (an older mite) has no plot.
std::vector<svg::Series> ground_plane_series(const fs::path& path) {
  const Csv csv = read_csv(path);
  std::vector<svg::Series> out;
  for (const auto& [prefix, label] : {std::pair<std::string, std::string>{"world_truth", "truth"},
                                      {"world_estimate", "estimate, raw"},
                                      {"world_aligned_estimate", "estimate, aligned"}}) {
    const auto* x = csv.column(prefix + "_x_m");
    const auto* y = csv.column(prefix + "_y_m");
    if (x && y) out.push_back({label, *x, *y, {}});
  }
  return out;
}

void collect_trajectory_files(const json& v, const fs::path& run_dir, std::vector<svg::Series>& tracks) {
  if (v.is_array()) {
    for (const auto& e : v) collect_trajectory_files(e, run_dir, tracks);
  } else if (v.is_object()) {
    const json* csv = field(v, "trajectory_csv");
    if (!csv || !csv->is_string() || csv->get<std::string>().find('/') != std::string::npos) return;
    const std::string task = field(v, "task") ? text_of(v, "task") + " " : std::string();
    for (auto& s : ground_plane_series(run_dir / csv->get<std::string>())) {
      s.label = task + s.label;
      tracks.push_back(std::move(s));
    }
  }
}

}  // namespace

std::string results_section(const json& robot, const fs::path& run_dir, const char* key, const std::string& title) {
  const json* section = field(robot, key);
  if (!section || section->is_null() || (section->is_array() && section->empty())) return "";
  std::vector<std::vector<std::string>> scalars;
  std::vector<svg::Series> paths, points;
  std::string matrices;
  collect_trajectory_files(*section, run_dir, paths);
  collect("", *section, scalars, points, matrices);
  std::string out = "<h3>" + html::escape(title) + "</h3>\n";
  if (!paths.empty()) {
    svg::XYPlot plot{"Camera path seen from above: truth vs estimate", "world x (m)", "world y (m)", paths, {}, true, false, true};
    out += "<figure>" + svg::xy_plot(plot) +
           "<figcaption>The ground plane in world axes, one metre as long on both. <i>raw</i>: the estimate as the robot "
           "made it, placed in the world by the true first camera pose; <i>aligned</i>: the estimate after the "
           "similarity (rotation, translation, scale) alignment that ATE is measured after.</figcaption></figure>\n";
  }
  if (!points.empty()) {
    svg::XYPlot plot{"Points", "x", "y", points, {}, true, false, true};
    out += "<figure>" + svg::xy_plot(plot) + "</figure>\n";
  }
  if (!scalars.empty()) out += html::table({"field", "value"}, scalars);
  return out + matrices;
}

}  // namespace mite::scenarios
