#include "scenarios/sweep/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "scenarios/json_reader.hpp"
#include "scenarios/load.hpp"
#include "scenarios/output_files.hpp"
#include "scenarios/sweep/html_page.hpp"
#include "scenarios/sweep/svg_plots.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t kMaxThumbnails = 12;
constexpr std::uintmax_t kMaxThumbnailBytes = 1u << 20;
constexpr std::uintmax_t kMaxCsvBytes = 64u << 20;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  if (in) s << in.rdbuf();
  return s.str();
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = static_cast<unsigned char>(bytes[i]);
    const std::uint32_t b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const std::uint32_t c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const std::uint32_t n = (a << 16) | (b << 8) | c;
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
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
std::string vector_text(const json* v) {
  if (!v || !v->is_array()) return "–";
  std::string out = "(";
  for (std::size_t i = 0; i < v->size(); ++i) out += (i ? ", " : "") + html::value_text((*v)[i]);
  return out + ")";
}
std::string row_cell(const std::string& s) { return html::escape(s); }

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // NaN for empty cells
};

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > kMaxCsvBytes) return csv;
  std::istringstream in(read_file(path));
  std::string line;
  if (!std::getline(in, line)) return csv;
  std::stringstream head(line);
  for (std::string name; std::getline(head, name, ',');) csv.header.push_back(name);
  csv.columns.resize(csv.header.size());
  while (std::getline(in, line)) {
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

std::string provenance(const json& report) {
  std::vector<std::vector<std::string>> rows;
  const json* scenario = field(report, "scenario");
  const json none = json::object();
  const json& s = scenario ? *scenario : none;
  rows.push_back({"scenario", row_cell(text_of(s, "name"))});
  rows.push_back({"scenario sha256", "<code>" + row_cell(text_of(s, "sha256")) + "</code>"});
  rows.push_back({"scenario file", "<code>" + row_cell(text_of(s, "source")) + "</code>"});
  rows.push_back({"seed", row_cell(text_of(report, "seed"))});
  rows.push_back({"trace hash", "<code>" + row_cell(text_of(report, "trace_hash")) + "</code>"});
  rows.push_back({"mite version", row_cell(text_of(report, "mite_version"))});
  const json* build = field(report, "build");
  rows.push_back({"build", build ? row_cell(text_of(*build, "type") + ", " + text_of(*build, "compiler")) : "–"});
  const json* renderer = field(report, "renderer");
  if (renderer && renderer->is_object())
    rows.push_back({"renderer", row_cell(text_of(*renderer, "vendor") + " " + text_of(*renderer, "renderer") + " (" +
                                         text_of(*renderer, "version") + ")" +
                                         (field(*renderer, "environment") ? ", " + text_of(*renderer, "environment") : ""))});
  else
    rows.push_back({"renderer", "none (no camera)"});
  rows.push_back({"report schema", row_cell(text_of(report, "schema"))});
  rows.push_back({"simulated", row_cell(html::number(number_of(report, "sim_time_s")) + " s, " + text_of(report, "events") + " events, " +
                                        text_of(report, "trace_records") + " trace records")});
  rows.push_back({"wall time", row_cell(html::number(number_of(report, "wall_time_s"), 3) + " s (" +
                                        html::number(number_of(report, "realtime_factor"), 3) + "x real time; not deterministic)")});
  const json* base = field(report, "base_station");
  if (base) rows.push_back({"base station energy", row_cell(html::number(number_of(*base, "energy_j")) + " J")});
  if (const json* channel = base ? field(*base, "channel") : nullptr; channel && channel->is_object()) {
    const json* wait = field(*channel, "queue_wait_s");
    rows.push_back({"shared channel",
                    row_cell(text_of(*channel, "transfers") + " transfers, busy " + html::number(number_of(*channel, "busy_s")) + " s (" +
                             html::number(100.0 * number_of(*channel, "utilisation"), 3) + " % of the run), wait per transfer mean " +
                             (wait ? html::number(number_of(*wait, "mean")) + " s, max " + html::number(number_of(*wait, "max")) + " s"
                                   : std::string("–")))});
  }
  return "<h2>Provenance</h2>\n" + html::table({"", ""}, rows);
}

std::string energy_section(const json& robot, const fs::path& run_dir) {
  std::string out;
  const json* energy = field(robot, "energy");
  if (energy) {
    std::vector<std::vector<std::string>> rows;
    if (const json* by = field(*energy, "by_category"); by && by->is_object())
      for (const auto& [k, v] : by->items()) rows.push_back({row_cell(k), "<span class=\"num\">" + row_cell(html::value_text(v)) + "</span>"});
    rows.push_back({"<b>total</b>", "<b>" + row_cell(text_of(*energy, "total_j")) + "</b>"});
    out += "<h3>Energy</h3>\n" + html::table({"category", "J"}, rows);
  }
  const json* csv_name = field(robot, "energy_csv");
  if (csv_name && csv_name->is_string() && csv_name->get<std::string>().find('/') == std::string::npos) {
    const Csv csv = read_csv(run_dir / csv_name->get<std::string>());
    std::size_t time_col = csv.header.size(), battery_col = csv.header.size();
    svg::StackedArea area{"Energy over time, stacked by category", "time (s)", "cumulative energy (J)", {}, {}, {}};
    for (std::size_t c = 0; c < csv.header.size(); ++c) {
      const std::string& h = csv.header[c];
      if (h == "time_s") time_col = c;
      else if (h == "battery_remaining_j") battery_col = c;
      else if (h != "total_j" && h.size() > 2 && h.substr(h.size() - 2) == "_j") {
        area.layer_labels.push_back(h.substr(0, h.size() - 2));
        area.layers.push_back(csv.columns[c]);
      }
    }
    if (time_col < csv.header.size() && !csv.columns[time_col].empty()) {
      area.x = csv.columns[time_col];
      out += "<figure>" + svg::stacked_area(area) + "<figcaption>From <code>" + html::escape(csv_name->get<std::string>()) +
             "</code>, one sample every /outputs/energy_interval_s.</figcaption></figure>\n";
      if (battery_col < csv.header.size() &&
          std::any_of(csv.columns[battery_col].begin(), csv.columns[battery_col].end(), [](double v) { return std::isfinite(v); })) {
        svg::XYPlot battery{"Battery remaining", "time (s)", "remaining (J)", {{"battery", area.x, csv.columns[battery_col], {}}}, {}, true, false, false};
        out += "<figure>" + svg::xy_plot(battery) + "</figure>\n";
      }
    }
  }
  if (energy)
    if (const json* components = field(*energy, "components"); components && components->is_array() && !components->empty()) {
      svg::HorizontalBars bars{"Energy per component", "J", {}, {}};
      std::vector<std::vector<std::string>> rows;
      for (const auto& c : *components) {
        bars.labels.push_back(text_of(c, "category") + "/" + text_of(c, "component"));
        bars.values.push_back(number_of(c, "joules"));
        rows.push_back({row_cell(text_of(c, "category")), row_cell(text_of(c, "component")), row_cell(text_of(c, "count")),
                        row_cell(text_of(c, "unit")), row_cell(text_of(c, "joules"))});
      }
      out += "<figure>" + svg::horizontal_bars(bars) + "</figure>\n" +
             html::table({"category", "component", "count", "unit", "J"}, rows);
    }
  return out;
}

std::string tasks_section(const json& robot) {
  const json* tasks = field(robot, "tasks");
  if (!tasks || !tasks->is_array() || tasks->empty()) return "";
  svg::GroupedBars bars{"Energy per task: chosen placements vs all on board vs all offloaded", "energy (J)", {},
                        {"actual", "onboard", "offload"}, {}};
  std::vector<std::vector<std::string>> rows;
  for (const auto& t : *tasks) {
    bars.categories.push_back(text_of(t, "name"));
    const json* e = field(t, "energy_j");
    const json none = json::object();
    const json& energy = e ? *e : none;
    bars.values.push_back({number_of(energy, "actual"), number_of(energy, "onboard"), number_of(energy, "offload")});
    const json* latency = field(t, "latency_s");
    rows.push_back({row_cell(text_of(t, "name")), row_cell(text_of(t, "placement")), row_cell(text_of(t, "invocations")),
                    row_cell(text_of(t, "offloaded")), row_cell(text_of(t, "delivered")), row_cell(text_of(t, "lost")),
                    row_cell(text_of(energy, "actual")), row_cell(text_of(energy, "onboard")),
                    row_cell(text_of(energy, "offload")), row_cell(text_of(t, "base_station_energy_j")),
                    latency ? row_cell(text_of(*latency, "mean") + " / " + text_of(*latency, "max")) : "–"});
  }
  return "<h3>Tasks: on board vs offload</h3>\n<figure>" + svg::grouped_bars(bars) + "</figure>\n" +
         html::table({"task", "placement", "invocations", "offloaded", "results delivered", "results lost", "paid J",
                      "all on board J", "all offloaded J", "base station J", "delivered latency mean / max (s)"},
                     rows);
}

std::string camera_section(const json& robot, const fs::path& run_dir) {
  const json* camera = field(robot, "camera");
  if (!camera || !camera->is_object()) return "";
  std::string out = "<h3>Camera</h3>\n<p>" + html::escape(text_of(*camera, "width") + "x" + text_of(*camera, "height") + ", " +
                                                           text_of(*camera, "frames") + " frames, " + text_of(*camera, "pixels_read") +
                                                           " pixels read, last frame hash ") +
                    "<code>" + html::escape(text_of(*camera, "last_frame_hash")) + "</code></p>\n";
  const std::string name = text_of(robot, "name");
  const fs::path dir = run_dir / "frames" / name;
  std::error_code ec;
  if (name.find('/') != std::string::npos || !fs::is_directory(dir, ec)) return out + "<p class=\"muted\">No frames written (mite run --frames N).</p>\n";
  std::vector<fs::path> pngs;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".png" && entry.is_regular_file(ec)) pngs.push_back(entry.path());
  std::sort(pngs.begin(), pngs.end());
  if (pngs.empty()) return out;
  // Evenly spaced frames, first and last included, so a long run still fits on the page.
  std::vector<std::size_t> pick;
  const std::size_t n = std::min(kMaxThumbnails, pngs.size());
  for (std::size_t i = 0; i < n; ++i) pick.push_back(n == 1 ? 0 : i * (pngs.size() - 1) / (n - 1));
  out += "<div class=\"thumbs\">";
  for (std::size_t i : pick) {
    if (fs::file_size(pngs[i], ec) > kMaxThumbnailBytes) continue;
    out += "<img alt=\"" + html::escape(pngs[i].filename().string()) + "\" title=\"" + html::escape(pngs[i].filename().string()) +
           "\" src=\"data:image/png;base64," + base64(read_file(pngs[i])) + "\">";
  }
  return out + "</div>\n<p class=\"muted\">" + std::to_string(pick.size()) + " of " + std::to_string(pngs.size()) +
         " frames in <code>frames/" + html::escape(name) + "/</code>.</p>\n";
}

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
    for (const auto& [k, child] : v.items()) collect(path.empty() ? k : path + "/" + k, child, scalars, tracks, matrices);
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

// A trajectory CSV (robots[].navigation[].trajectory_csv): every pair of columns PREFIX_x_m,
// PREFIX_y_m is one path in the plane (truth, estimate).
std::vector<svg::Series> trajectory_series(const fs::path& path) {
  const Csv csv = read_csv(path);
  std::vector<svg::Series> out;
  for (std::size_t c = 0; c < csv.header.size(); ++c) {
    const std::string& h = csv.header[c];
    if (h.size() < 5 || h.substr(h.size() - 4) != "_x_m") continue;
    const std::string prefix = h.substr(0, h.size() - 4);
    for (std::size_t d = 0; d < csv.header.size(); ++d)
      if (csv.header[d] == prefix + "_y_m") out.push_back({prefix, csv.columns[c], csv.columns[d], {}});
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
    for (auto& s : trajectory_series(run_dir / csv->get<std::string>())) {
      s.label = task + s.label;
      tracks.push_back(std::move(s));
    }
  }
}

std::string results_section(const json& robot, const fs::path& run_dir, const char* key, const std::string& title,
                            const std::string& plot_title) {
  const json* section = field(robot, key);
  if (!section || section->is_null() || (section->is_array() && section->empty())) return "";
  std::vector<std::vector<std::string>> scalars;
  std::vector<svg::Series> tracks;
  std::string matrices;
  collect_trajectory_files(*section, run_dir, tracks);
  collect("", *section, scalars, tracks, matrices);
  std::string out = "<h3>" + html::escape(title) + "</h3>\n";
  if (!tracks.empty()) {
    svg::XYPlot plot{plot_title, "x (m)", "y (m)", tracks, {}, true, false, true};
    out += "<figure>" + svg::xy_plot(plot) + "</figure>\n";
  }
  if (!scalars.empty()) out += html::table({"field", "value"}, scalars);
  return out + matrices;
}

std::string robot_section(const json& robot, const fs::path& run_dir) {
  std::string out = "<h2>Robot " + html::escape(text_of(robot, "name")) + " <span class=\"muted\">(" +
                    html::escape(text_of(robot, "kind")) + ", id " + html::escape(text_of(robot, "id")) + ")</span></h2>\n";
  std::vector<std::vector<std::string>> pose;
  if (const json* final_state = field(robot, "final")) {
    pose.push_back({"position (m)", row_cell(vector_text(field(*final_state, "position_m")))});
    pose.push_back({"orientation (w, x, y, z)", row_cell(vector_text(field(*final_state, "orientation_wxyz")))});
    pose.push_back({"linear velocity (m/s)", row_cell(vector_text(field(*final_state, "linear_velocity_m_s")))});
  }
  if (const json* battery = field(robot, "battery"); battery && battery->is_object())
    pose.push_back({"battery", row_cell(text_of(*battery, "remaining_j") + " of " + text_of(*battery, "capacity_j") + " J left" +
                                        (field(*battery, "depleted_at_s") && !(*battery)["depleted_at_s"].is_null()
                                             ? ", depleted at " + text_of(*battery, "depleted_at_s") + " s"
                                             : ""))});
  else
    pose.push_back({"battery", "unlimited supply"});
  out += "<h3>Final state</h3>\n" + html::table({"", ""}, pose);
  out += energy_section(robot, run_dir);
  out += tasks_section(robot);
  out += camera_section(robot, run_dir);
  out += results_section(robot, run_dir, "navigation", "Navigation", "Trajectory in the plane: truth vs estimate (x, y)");
  out += results_section(robot, run_dir, "classification", "Classification", "Points");
  return out;
}

}  // namespace

std::string report_html(const json& report, const std::string& run_dir) {
  const json* scenario = field(report, "scenario");
  const std::string name = scenario ? text_of(*scenario, "name") : "run";
  std::string body = "<h1>mite run " + html::escape(name) + "</h1>\n";
  body += provenance(report);
  if (const json* robots = field(report, "robots"); robots && robots->is_array())
    for (const auto& robot : *robots) body += robot_section(robot, run_dir);
  body += "<p class=\"muted\">Built by mite from report.json (schema in docs/REPORT.md) and the run's CSV and PNG files; "
          "`mite report DIR` rebuilds it.</p>\n";
  return html::page("mite run " + name, body);
}

void write_report_html(const std::string& run_dir) {
  const fs::path path = fs::path(run_dir) / "report.json";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError({run_dir + ": no report.json (expected the output folder of `mite run`)"});
  json report;
  try {
    report = json::parse(read_file(path));
  } catch (const json::parse_error& e) {
    throw InputError({path.string() + ": invalid JSON: " + e.what()});
  }
  if (!report.is_object()) throw InputError({path.string() + ": expected a JSON object at the top level"});
  const json* schema = field(report, "schema");
  if (!schema || !schema->is_string() || schema->get<std::string>().rfind("mite.report/", 0) != 0)
    throw InputError({path.string() + ": /schema: expected \"mite.report/N\", got " + (schema ? describe_value(*schema) : std::string("nothing"))});
  write_file_atomic((fs::path(run_dir) / "report.html").string(), report_html(report, run_dir));
}

}  // namespace mite::scenarios
