#include "scenarios/report/mission_html.hpp"

#include <cmath>

#include "scenarios/report/html_page.hpp"
#include "scenarios/report/report_inputs.hpp"
#include "scenarios/report/svg_plots.hpp"
#include "scenarios/tasks/mission_report.hpp"

namespace mite::scenarios {
namespace {

using nlohmann::json;
using report_inputs::number_of;
using report_inputs::text_of;

// A number to 4 significant digits, or `missing` when it is absent or null (report.json's null
// for "none", which a reader should not see as "null").
std::string number_text(const json& object, const char* key, const char* missing = "–") {
  const double v = number_of(object, key);
  return std::isfinite(v) ? html::number(v, 4) : missing;
}
std::string percent_text(const json& object, const char* key) {
  const double v = number_of(object, key);
  return std::isfinite(v) ? html::number(100.0 * v, 3) + " %" : "–";
}

std::string turned_home_text(const json& turn) {
  if (!std::isfinite(number_of(turn, "at_s"))) return "no";
  return "at " + number_text(turn, "at_s") + " s: " + return_reason_text(text_of(turn, "reason"));
}

// Found by the robot itself, else reported by a teammate (true or false), else not found.
std::string target_text(const json& target) {
  if (target["found"].get<bool>()) return "found at " + number_text(target, "time_to_find_s") + " s";
  const json* reported = report_inputs::field(target, "reported");
  if (!reported || !reported->is_object()) return "not found";
  return "reported by " + text_of(*reported, "from") + " at " + number_text(*reported, "received_at_s") + " s (" +
         ((*reported)["correct"].get<bool>() ? "a true find" : "a false find: no such card there") + ")";
}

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
  // The cells pale and small, the marks on them large: a card must stand out of the coverage.
  svg::Series seen{"seen (true footprint)", {}, {}, {}, 2.5, "#aec7e8"}, found{"card found", {}, {}, {}, 6, "#2ca02c"},
      missed{"card missed", {}, {}, {}, 6, "#ff7f0e"}, wrong{"false find", {}, {}, {}, 6, "#d62728"},
      other{"card, not a target", {}, {}, {}, 6, "#7f7f7f"}, home{"home", {}, {}, {}, 6, "#9467bd"},
      low{"battery rule fired", {}, {}, {}, 6, "#8c564b"};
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
  for (const auto& card : top["cards"])
    add_point(card["found"].get<bool>() ? found : card.value("target", true) ? missed : other, card["position_m"]);
  for (const auto& f : mission["finds"])
    if (!f["correct"].get<bool>()) add_point(wrong, json::array({f["position_m"][0], f["position_m"][1]}));
  add_point(home, top["home_m"]);
  add_point(low, top["battery_low_m"]);
  for (svg::Series* s : {&seen, &found, &missed, &other, &wrong, &home, &low})
    if (!s->x.empty()) plot.series.push_back(*s);  // no legend entry for what is not on the map
  return svg::xy_plot(plot);
}

}  // namespace

std::string mission_section(const json& robot) {
  if (!robot.contains("mission") || !robot["mission"].is_array()) return "";
  std::string out;
  for (const auto& m : robot["mission"]) {
    if (!m.is_object() || !m.contains("top_down")) continue;
    std::vector<std::vector<std::string>> rows = {
        {"outcome", std::string(m["success"].get<bool>() ? "success" : "failure") + ", " + mission_end_text(text_of(m, "end"))},
        {"targets found", text_of(m, "targets_found") + " of " + text_of(m, "targets_total")},
        {"false finds (a target class where no such card is)", text_of(m, "false_finds")},
        {"turned home", turned_home_text(m["return"])},
        {"mission time (s)", number_text(m, "mission_time_s")},
        {"distance travelled (m)", number_text(m, "distance_m")},
        {"collisions", text_of(m, "collisions")},
        {"coverage of the arena (true camera footprint)", percent_text(m, "coverage")},
        {"coverage in the robot's own map", percent_text(m, "estimated_coverage")},
        {"final localisation error (m)", number_text(m, "final_localisation_error_m")},
        {"energy (J)", number_text(m["energy_j"], "total")},
        {"energy per found target (J)", number_text(m, "energy_per_found_target_j", "— (no target found)")},
        {"battery left (J)", number_text(m, "battery_left_j", "— (no battery: an unlimited supply)")},
        {"steers on", text_of(m, "state_source") == "truth" ? "the true state (oracle baseline)" : "its own state estimate"},
        {"map of obstacles", text_of(m, "map") == "known" ? "known in advance" : "learnt from bumps"}};
    if (m.contains("cards_received") && !m["cards_received"].empty())
      rows.push_back({"cards received from teammates", std::to_string(m["cards_received"].size()) + " (" +
                                                           text_of(m, "false_reports_received") + " of a target class where no such card is)"});
    for (const auto& t : m["targets"]) rows.push_back({"target " + t["class"].get<std::string>(), target_text(t)});
    for (auto& row : rows) row[1] = html::escape(row[1]);
    // The task's name only when it says more than the kind ("Mission", not "Mission mission").
    const std::string task = text_of(m, "task");
    out += "<h3>Mission" + (task == "mission" ? std::string() : " <span class=\"muted\">(task " + html::escape(task) + ")</span>") +
           "</h3>\n" + html::table({"", ""}, rows);
    out += outline_map(m["top_down"]) + marks_map(m["top_down"], m);
  }
  return out;
}

}  // namespace mite::scenarios
