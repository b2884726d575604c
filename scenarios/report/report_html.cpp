#include "scenarios/report/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "energy/usage.hpp"
#include "scenarios/config/json_reader.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/run/output_files.hpp"
#include "scenarios/report/html_page.hpp"
#include "scenarios/report/mission_html.hpp"
#include "scenarios/report/report_inputs.hpp"
#include "scenarios/report/report_results_html.hpp"
#include "scenarios/report/svg_plots.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace report_inputs;  // the run folder's fields and CSVs

constexpr std::size_t kMaxThumbnails = 12;
constexpr std::uintmax_t kMaxThumbnailBytes = 1u << 20;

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

std::string vector_text(const json* v) {
  if (!v || !v->is_array()) return "–";
  std::string out = "(";
  for (std::size_t i = 0; i < v->size(); ++i) out += (i ? ", " : "") + html::value_text((*v)[i]);
  return out + ")";
}
std::string row_cell(const std::string& s) { return html::escape(s); }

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
    if (const json* by = field(*energy, "by_category"); by && by->is_object()) {
      // The documented order (energy::kAllCategories), not the JSON object's alphabetical one;
      // a category a newer report adds comes after them.
      std::vector<std::string> order;
      for (auto c : energy::kAllCategories) order.emplace_back(energy::category_name(c));
      for (const auto& [k, v] : by->items())
        if (std::find(order.begin(), order.end(), k) == order.end()) order.push_back(k);
      for (const auto& k : order)
        if (const json* v = field(*by, k.c_str()))
          rows.push_back({row_cell(k), "<span class=\"num\">" + row_cell(html::value_text(*v)) + "</span>"});
    }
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
      // Log scale: the IMU's or the rotors' joules are orders of magnitude above a compute
      // component's, which would not show as a bar on a linear axis. A component booked in
      // several units (MACs, element-wise ops, comparisons) gets one bar per unit, named by it.
      svg::HorizontalBars bars{"Energy per component (log scale)", "J", "energy (J, log scale)", {}, {}, true};
      std::vector<std::vector<std::string>> rows;
      for (const auto& c : *components) {
        bars.labels.push_back(text_of(c, "category") + "/" + text_of(c, "component") + " (" + text_of(c, "unit") + ")");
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
  svg::GroupedBars bars{"Energy per task: chosen placements vs all on board vs all offloaded", "energy (J, log scale)", {},
                        {"actual", "all on board", "all offloaded"}, {}, true};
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
  out += mission_section(robot);
  out += "<h3>Final state</h3>\n" + html::table({"", ""}, pose);
  out += energy_section(robot, run_dir);
  out += tasks_section(robot);
  out += camera_section(robot, run_dir);
  out += results_section(robot, run_dir, "navigation", "Navigation");
  out += results_section(robot, run_dir, "classification", "Classification");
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
