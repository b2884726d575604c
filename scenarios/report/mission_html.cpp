#include "scenarios/report/mission_html.hpp"

#include "scenarios/report/html_page.hpp"
#include "scenarios/report/report_inputs.hpp"
#include "scenarios/report/svg_plots.hpp"

namespace mite::scenarios {
namespace {

using nlohmann::json;
using report_inputs::text_of;

void add_point(svg::Series& s, const json& xy) {
  if (!xy.is_array() || xy.size() != 2 || !xy[0].is_number() || !xy[1].is_number()) return;
  s.x.push_back(xy[0].get<double>());
  s.y.push_back(xy[1].get<double>());
}

svg::Series path_series(const std::string& label, const json& points) {
  svg::Series s{label, {}, {}, {}};
  if (points.is_array())
    for (const auto& p : points) add_point(s, p);
  return s;
}

// The outlines: the arena and each obstacle's box (round ones by their bounding square), each a
// closed polyline; the paths.
std::string outline_map(const json& top) {
  svg::XYPlot plot{"Top-down: paths", "x (m)", "y (m)", {}, {}, true, false, true};
  const json& lo = top["arena_min_m"];
  const json& hi = top["arena_max_m"];
  const double x0 = lo[0].get<double>(), y0 = lo[1].get<double>(), x1 = hi[0].get<double>(), y1 = hi[1].get<double>();
  plot.series.push_back({"arena", {x0, x1, x1, x0, x0}, {y0, y0, y1, y1, y0}, {}});
  for (const auto& o : top["obstacles"]) {
    const double cx = o["centre_m"][0].get<double>(), cy = o["centre_m"][1].get<double>();
    const double hx = o["half_size_m"][0].get<double>(), hy = o["half_size_m"][1].get<double>();
    plot.series.push_back({"obstacle " + o["name"].get<std::string>(), {cx - hx, cx + hx, cx + hx, cx - hx, cx - hx},
                           {cy - hy, cy - hy, cy + hy, cy + hy, cy - hy}, {}});
  }
  plot.series.push_back(path_series("true path", top["true_path"]));
  plot.series.push_back(path_series("estimated path", top["estimated_path"]));
  return svg::xy_plot(plot);
}

// The points: cells the camera truly saw, cards by outcome, home, the battery's turn.
std::string marks_map(const json& top, const json& mission) {
  svg::XYPlot plot{"Top-down: coverage and cards", "x (m)", "y (m)", {}, {}, false, true, true};
  svg::Series seen{"seen (true footprint)", {}, {}, {}}, found{"card found", {}, {}, {}}, missed{"card missed", {}, {}, {}},
      wrong{"false find", {}, {}, {}}, home{"home", {}, {}, {}}, low{"battery rule fired", {}, {}, {}};
  const double cell = top["cell_m"].get<double>();
  const double x0 = top["arena_min_m"][0].get<double>(), y0 = top["arena_min_m"][1].get<double>();
  const json& rows = top["coverage_rows"];
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string row = rows[r].get<std::string>();
    for (std::size_t c = 0; c < row.size(); ++c)
      if (row[c] == '1') {
        seen.x.push_back(x0 + (static_cast<double>(c) + 0.5) * cell);
        seen.y.push_back(y0 + (static_cast<double>(r) + 0.5) * cell);
      }
  }
  for (const auto& card : top["cards"]) add_point(card["found"].get<bool>() ? found : missed, card["position_m"]);
  for (const auto& f : mission["finds"])
    if (!f["correct"].get<bool>()) add_point(wrong, json::array({f["position_m"][0], f["position_m"][1]}));
  add_point(home, top["home_m"]);
  add_point(low, top["battery_low_m"]);
  plot.series = {seen, found, missed, wrong, home, low};
  return svg::xy_plot(plot);
}

}  // namespace

std::string mission_section(const json& robot) {
  if (!robot.contains("mission") || !robot["mission"].is_array()) return "";
  std::string out;
  for (const auto& m : robot["mission"]) {
    if (!m.is_object() || !m.contains("top_down")) continue;
    std::vector<std::vector<std::string>> rows = {
        {"outcome", std::string(m["success"].get<bool>() ? "success" : "failure") + ", ended at " + text_of(m, "end")},
        {"targets found", text_of(m, "targets_found") + " of " + text_of(m, "targets_total") + " (" + text_of(m, "false_finds") + " false)"},
        {"mission time (s)", text_of(m, "mission_time_s")},
        {"distance travelled (m)", text_of(m, "distance_m")},
        {"collisions", text_of(m, "collisions")},
        {"coverage of the arena (true footprint)", text_of(m, "coverage")},
        {"final localisation error (m)", text_of(m, "final_localisation_error_m")},
        {"energy (J)", text_of(m["energy_j"], "total")},
        {"energy per found target (J)", text_of(m, "energy_per_found_target_j")},
        {"battery left (J)", text_of(m, "battery_left_j")},
        {"state source, map", text_of(m, "state_source") + ", " + text_of(m, "map")}};
    for (const auto& t : m["targets"])
      rows.push_back({"target " + t["class"].get<std::string>(),
                      t["found"].get<bool>() ? "found at " + text_of(t, "time_to_find_s") + " s" : "not found"});
    for (auto& row : rows) row[1] = html::escape(row[1]);
    out += "<h3>Mission " + html::escape(text_of(m, "task")) + "</h3>\n" + html::table({"", ""}, rows);
    out += outline_map(m["top_down"]) + marks_map(m["top_down"], m);
  }
  return out;
}

}  // namespace mite::scenarios
