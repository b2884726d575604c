#include "scenarios/tasks/mission_report.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "energy/usage.hpp"

namespace mite::scenarios {
namespace {

using nlohmann::json;

json xy(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

std::string class_name(const MissionConfig& m, int id) {
  return id >= 0 && static_cast<std::size_t>(id) < m.class_names.size() ? m.class_names[static_cast<std::size_t>(id)]
                                                                          : std::to_string(id);
}

// The nearest card of class `class_id` within kFindMatchRadiusM of `position_m`, if any.
std::optional<std::size_t> matching_card(const MissionConfig& m, int class_id, const Eigen::Vector3d& position_m) {
  std::optional<std::size_t> best;
  double best_d = kFindMatchRadiusM;
  for (std::size_t i = 0; i < m.cards.size(); ++i) {
    if (m.cards[i].label != class_id) continue;
    const double d = (m.cards[i].position_m.head<2>() - position_m.head<2>()).norm();
    if (d <= best_d) best = i, best_d = d;
  }
  return best;
}
std::optional<std::size_t> matching_card(const MissionConfig& m, const explore::FoundCard& f) {
  return matching_card(m, f.class_id, f.position_m);
}

// Rows of the true coverage grid, bottom (min y) first: '1' seen, '0' not, '#' obstacle.
json coverage_rows(const explore::GridMap& g) {
  json rows = json::array();
  for (int r = 0; r < g.rows; ++r) {
    std::string row;
    for (int col = 0; col < g.cols; ++col) {
      const auto i = static_cast<std::size_t>(r * g.cols + col);
      row += g.cells[i] == explore::Cell::blocked ? '#' : g.seen[i] ? '1' : '0';
    }
    rows.push_back(row);
  }
  return rows;
}

json path_json(const std::vector<Eigen::Vector2d>& path) {
  json out = json::array();
  for (const auto& p : path) out.push_back(xy(p));
  return out;
}

}  // namespace

json mission_json(const MissionConfig& m, const MissionLog& log) {
  const double end_s = log.ended_at ? sim::to_seconds(*log.ended_at) : 0.0;
  // The finds, scored: correct when a card of the class lies near; each card found or missed.
  json finds = json::array();
  std::vector<bool> card_found(m.cards.size(), false);
  std::int64_t false_finds = 0;
  for (const auto& f : log.found) {
    const auto card = matching_card(m, f);
    const bool target = std::find(m.targets.begin(), m.targets.end(), f.class_id) != m.targets.end();
    if (card) card_found[*card] = true;
    else if (target) ++false_finds;
    json row = {{"class", class_name(m, f.class_id)}, {"target", target}, {"time_s", sim::to_seconds(f.time)},
                {"position_m", json::array({f.position_m.x(), f.position_m.y(), f.position_m.z()})}, {"sightings", f.sightings},
                {"correct", card.has_value()}, {"card", card ? json(m.cards[*card].name) : json(nullptr)},
                {"error_m", card ? json((m.cards[*card].position_m.head<2>() - f.position_m.head<2>()).norm()) : json(nullptr)}};
    finds.push_back(row);
  }
  // A teammate's card, scored like a find of one's own: the receiver trusted it either way.
  json received = json::array();
  std::int64_t false_reports = 0;
  for (const auto& r : log.received) {
    const auto card = matching_card(m, r.class_id, r.position_m);
    const bool target = std::find(m.targets.begin(), m.targets.end(), r.class_id) != m.targets.end();
    false_reports += target && !card;
    received.push_back({{"from", r.from}, {"class", class_name(m, r.class_id)}, {"target", target},
                        {"found_at_s", sim::to_seconds(r.found_at)}, {"received_at_s", sim::to_seconds(r.received_at)},
                        {"position_m", json::array({r.position_m.x(), r.position_m.y(), r.position_m.z()})},
                        {"correct", card.has_value()}, {"card", card ? json(m.cards[*card].name) : json(nullptr)}});
  }
  json targets = json::array();
  std::int64_t found_targets = 0, reported_targets = 0;
  for (const int id : m.targets) {
    json first = nullptr;
    for (const auto& f : log.found)
      if (f.class_id == id && matching_card(m, f)) {
        first = sim::to_seconds(f.time);
        break;
      }
    // A teammate's report of the class: the first true one, else the first (which stopped the search).
    json reported = nullptr;
    for (std::size_t i = 0; i < log.received.size(); ++i) {
      if (log.received[i].class_id != id || (!reported.is_null() && !received[i]["correct"].get<bool>())) continue;
      reported = {{"from", log.received[i].from}, {"received_at_s", sim::to_seconds(log.received[i].received_at)},
                  {"correct", received[i]["correct"]}};
      if (reported["correct"].get<bool>()) break;
    }
    found_targets += !first.is_null();
    reported_targets += first.is_null() && !reported.is_null() && reported["correct"].get<bool>();
    targets.push_back({{"class", class_name(m, id)}, {"found", !first.is_null()}, {"time_to_find_s", first}, {"reported", reported}});
  }
  json cards = json::array();
  for (std::size_t i = 0; i < m.cards.size(); ++i) {
    const bool target = std::find(m.targets.begin(), m.targets.end(), m.cards[i].label) != m.targets.end();
    cards.push_back({{"name", m.cards[i].name}, {"class", class_name(m, m.cards[i].label)}, {"target", target},
                     {"position_m", xy(m.cards[i].position_m.head<2>())}, {"found", static_cast<bool>(card_found[i])}});
  }
  json energy = json::object();
  double total = 0;
  for (std::size_t i = 0; i < log.energy_by_category_j.size() && i < energy::kCategoryCount; ++i) {
    energy[std::string(energy::category_name(energy::kAllCategories[i]))] = log.energy_by_category_j[i];
    total += log.energy_by_category_j[i];
  }
  // Every target truly found, by the robot or by a teammate whose find it received.
  const bool all_found = found_targets + reported_targets == static_cast<std::int64_t>(m.targets.size());
  json obstacles = json::array();
  for (const auto& o : m.obstacles)
    obstacles.push_back({{"name", o.name}, {"kind", o.shape.kind == sim::ShapeKind::box ? "box" : "round"},
                         {"centre_m", xy(o.pose.position.head<2>())},
                         {"half_size_m", o.shape.kind == sim::ShapeKind::box ? xy(o.shape.size.head<2>() / 2.0) : xy({o.shape.radius, o.shape.radius})}});
  return {
      {"task", log.task},
      {"success", all_found && log.end_reason == "home"},
      {"end", log.end_reason},
      {"state_source", m.estimator.state_source == StateSource::truth ? "truth" : "estimate"},
      {"map", m.map == MapMode::known ? "known" : "bump"},
      {"mission_time_s", end_s},
      {"targets", targets},
      {"targets_found", found_targets},
      {"targets_total", m.targets.size()},
      {"false_finds", false_finds},
      {"targets_reported", reported_targets},
      {"false_reports_received", false_reports},
      {"finds", finds},
      {"cards_received", received},
      {"return", {{"reason", log.return_reason.empty() ? json(nullptr) : json(log.return_reason)},
                  {"at_s", log.return_at ? json(sim::to_seconds(*log.return_at)) : json(nullptr)}}},
      {"distance_m", log.distance_m},
      {"estimated_distance_m", log.estimated_distance_m},
      {"collisions", log.collisions},
      {"coverage", explore::coverage_fraction(log.true_coverage)},
      {"estimated_coverage", log.estimated_coverage},
      {"final_localisation_error_m", log.final_localisation_error_m},
      {"energy_j", {{"total", total}, {"by_category", energy}}},
      {"energy_per_found_target_j", found_targets > 0 ? json(total / static_cast<double>(found_targets)) : json(nullptr)},
      {"battery_left_j", log.battery_limited ? json(log.battery_left_j) : json(nullptr)},
      {"control_steps", log.control_steps},
      {"replans", log.replans},
      {"top_down",
       {{"arena_min_m", xy(m.arena_min_m)}, {"arena_max_m", xy(m.arena_max_m)}, {"cell_m", m.cell_m}, {"home_m", xy(m.home_m)},
        {"coverage_rows", coverage_rows(log.true_coverage)}, {"true_path", path_json(log.true_path)},
        {"estimated_path", path_json(log.estimated_path)}, {"cards", cards}, {"obstacles", obstacles},
        {"battery_low_m", log.battery_low_at_m ? xy(*log.battery_low_at_m) : json(nullptr)}}},
  };
}

std::string mission_end_text(const std::string& end) {
  if (end == "home") return "ended at home";
  if (end == "depleted") return "ran out of battery";
  if (end == "duration") return "was still out when the run ended";
  return "ended: " + end;
}

std::string return_reason_text(const std::string& reason) {
  if (reason == "battery") return "battery low";
  if (reason == "explored") return "nothing left to explore";
  return reason;  // "all targets found" reads as it is
}

}  // namespace mite::scenarios
