#include "scenarios/sweep/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>


namespace mite::scenarios {
namespace {

using ojson = nlohmann::ordered_json;

ojson stats(const std::vector<double>& xs) {
  const std::size_t n = xs.size();
  if (n == 0) return {{"n", 0}, {"mean", nullptr}, {"std", nullptr}, {"stderr", nullptr}, {"min", nullptr}, {"max", nullptr}};
  // Summing differences from the first value keeps the mean of equal values exact (a plain
  // sum of three 3.1e-6 gives 3.0999999999999995e-06).
  double shifted = 0, lo = xs[0], hi = xs[0];
  for (double x : xs) shifted += x - xs[0], lo = std::min(lo, x), hi = std::max(hi, x);
  const double mean = xs[0] + shifted / static_cast<double>(n);
  ojson s = {{"n", n}, {"mean", mean}};
  if (n >= 2) {
    double squares = 0;
    for (double x : xs) squares += (x - mean) * (x - mean);
    const double sd = std::sqrt(squares / static_cast<double>(n - 1));
    s["std"] = sd;
    s["stderr"] = sd / std::sqrt(static_cast<double>(n));
  } else {
    s["std"] = nullptr;
    s["stderr"] = nullptr;
  }
  s["min"] = lo;
  s["max"] = hi;
  return s;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Axis values exactly as the sweep gave them: strings bare, everything else as JSON.
std::string csv_value(const ojson& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string csv_number(const ojson& v) {
  if (!v.is_number()) return "";
  return v.dump();  // shortest text that reads back to the same double
}

}  // namespace

std::vector<std::string> summary_metrics(const SweepSpec& spec) {
  std::vector<std::string> names{"sim_time_s"};
  for (const auto& m : spec.metrics)
    if (m != "/sim_time_s") names.push_back(m);
  return names;
}

ojson summarise(const SweepSpec& spec, const std::vector<PlannedRun>& plan, const std::map<std::string, ResultLine>& results) {
  const std::vector<std::string> metrics = summary_metrics(spec);
  ojson axes = ojson::array();
  for (const auto& a : spec.axes) axes.push_back({{"pointer", a.pointer}, {"values", a.values}});
  ojson cells = ojson::array();
  std::size_t finished = 0, ok = 0;
  for (std::size_t first = 0; first < plan.size();) {
    std::size_t last = first;
    while (last < plan.size() && plan[last].cell == plan[first].cell) ++last;
    ojson overrides = ojson::object();
    for (const auto& [pointer, value] : plan[first].overrides) overrides[pointer] = value;
    std::map<std::string, std::vector<double>> values;
    std::set<std::string> hashes;
    std::size_t cell_finished = 0, cell_ok = 0;
    for (std::size_t r = first; r < last; ++r) {
      const auto it = results.find(plan[r].id);
      if (it == results.end()) continue;
      ++cell_finished;
      const ojson& line = it->second.value;
      if (line.value("exit_code", -1) != 0) continue;
      ++cell_ok;
      if (line.contains("trace_hash") && line["trace_hash"].is_string()) hashes.insert(line["trace_hash"].get<std::string>());
      for (const auto& m : metrics) {
        const ojson* v = nullptr;
        if (m == "sim_time_s") v = line.contains("sim_time_s") ? &line["sim_time_s"] : nullptr;
        else if (line.contains("metrics") && line["metrics"].contains(m)) v = &line["metrics"][m];
        if (v && v->is_number()) values[m].push_back(v->get<double>());
        else if (v && v->is_boolean()) values[m].push_back(v->get<bool>() ? 1.0 : 0.0);
      }
    }
    ojson metric_stats = ojson::object();
    for (const auto& m : metrics) metric_stats[m] = stats(values[m]);
    cells.push_back({{"cell", plan[first].cell},
                     {"overrides", overrides},
                     {"runs", last - first},
                     {"finished", cell_finished},
                     {"ok", cell_ok},
                     {"distinct_trace_hashes", hashes.size()},
                     {"metrics", metric_stats}});
    finished += cell_finished;
    ok += cell_ok;
    first = last;
  }
  return {{"schema", "mite.sweep_summary/1"},
          {"sweep", {{"name", spec.name}, {"source", spec.source}, {"scenario", spec.scenario_path},
                     {"scenario_sha256", spec.scenario_sha256}, {"fingerprint", sweep_fingerprint(spec)}}},
          {"axes", axes},
          {"seeds", spec.seeds},
          {"metrics", metrics},
          {"runs", {{"total", plan.size()}, {"finished", finished}, {"ok", ok}, {"failed", finished - ok}}},
          {"cells", cells}};
}

std::string summary_csv(const ojson& summary) {
  std::string out = "cell";
  // Appending piece by piece (not "," + text) also keeps GCC 12's -Wrestrict false positive away.
  auto field = [&out](const std::string& text) {
    out += ',';
    out += text;
  };
  for (const auto& a : summary["axes"]) field(csv_field(a["pointer"].get<std::string>()));
  field("runs,finished,ok");
  for (const auto& m : summary["metrics"]) {
    const std::string name = m.get<std::string>();
    for (const char* stat : {" mean", " std", " stderr", " n"}) field(csv_field(name + stat));
  }
  out += '\n';
  for (const auto& cell : summary["cells"]) {
    out += std::to_string(cell["cell"].get<std::size_t>());
    for (const auto& a : summary["axes"]) field(csv_field(csv_value(cell["overrides"][a["pointer"].get<std::string>()])));
    field(cell["runs"].dump());
    field(cell["finished"].dump());
    field(cell["ok"].dump());
    for (const auto& m : summary["metrics"]) {
      const ojson& s = cell["metrics"][m.get<std::string>()];
      field(csv_number(s["mean"]));
      field(csv_number(s["std"]));
      field(csv_number(s["stderr"]));
      field(s["n"].dump());
    }
    out += '\n';
  }
  return out;
}

std::optional<double> constant_metric(const ojson& summary, const std::string& metric) {
  std::optional<double> seen;
  for (const auto& cell : summary["cells"]) {
    const ojson& st = cell["metrics"][metric];
    if (!st["min"].is_number()) continue;  // no numeric value in this cell
    const double lo = st["min"].get<double>(), hi = st["max"].get<double>();
    if (lo != hi || (seen && *seen != lo)) return std::nullopt;
    seen = lo;
  }
  return seen;
}

namespace {

// %.6g, as summary.html shows numbers; "-" for a missing one.
std::string short_number(const ojson& v) {
  if (!v.is_number()) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
  return buf;
}

}  // namespace

std::string summary_text(const ojson& summary) {
  std::vector<std::string> varying, constant;
  for (const auto& m : summary["metrics"])
    (constant_metric(summary, m.get<std::string>()) ? constant : varying).push_back(m.get<std::string>());
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header{"cell"};
  for (const auto& a : summary["axes"]) header.push_back(a["pointer"].get<std::string>());
  header.push_back("ok");
  for (const auto& m : varying) header.push_back(m + " mean"), header.push_back("std");
  rows.push_back(header);
  for (const auto& cell : summary["cells"]) {
    std::vector<std::string> row{std::to_string(cell["cell"].get<std::size_t>())};
    for (const auto& a : summary["axes"]) row.push_back(csv_value(cell["overrides"][a["pointer"].get<std::string>()]));
    row.push_back(cell["ok"].dump() + "/" + cell["runs"].dump());
    for (const auto& m : varying) {
      const ojson& st = cell["metrics"][m];
      row.push_back(short_number(st["mean"]));
      row.push_back(short_number(st["std"]));
    }
    rows.push_back(row);
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      // Axis values and text columns to the left, numbers to the right, two spaces apart.
      const std::string pad(width[c] - row[c].size(), ' ');
      line += (c ? "  " : "") + (c == 0 || c > summary["axes"].size() ? pad + row[c] : row[c] + pad);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  for (const auto& m : constant) out += "same in every run: " + m + " = " + short_number(*constant_metric(summary, m)) + "\n";
  return out;
}

}  // namespace mite::scenarios
