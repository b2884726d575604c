#include "scenarios/sweep/summary_html.hpp"

#include <limits>
#include <map>

#include "scenarios/report/html_page.hpp"
#include "scenarios/sweep/summary.hpp"
#include "scenarios/report/svg_plots.hpp"

namespace mite::scenarios {
namespace {

using ojson = nlohmann::ordered_json;

double number_or_nan(const ojson& v) { return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

// The unit a report pointer's value has, from the suffix of its last step that has one
// (/robots/0/energy/total_j: J; .../latency_s/mean: s); energy categories are joules too.
std::string unit_of(const std::string& pointer) {
  static const std::pair<const char*, const char*> suffixes[] = {{"_j", "J"}, {"_s", "s"}, {"_m", "m"}, {"_m2", "m²"},
                                                                 {"_w", "W"}, {"_hz", "Hz"}, {"_percent", "%"}};
  if (pointer.find("/energy/by_category/") != std::string::npos) return "J";
  for (std::size_t end = pointer.size(); end != std::string::npos && end > 0;) {
    const std::size_t start = pointer.rfind('/', end - 1);
    const std::string step = pointer.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1));
    for (const auto& [suffix, unit] : suffixes) {
      const std::string s(suffix);
      if (step.size() > s.size() && step.compare(step.size() - s.size(), s.size(), s) == 0) return unit;
    }
    end = start;
  }
  return "";
}

std::string cell_number(const ojson& v) { return "<td class=\"num\">" + (v.is_number() ? html::number(v.get<double>()) : std::string("–")) + "</td>"; }

}  // namespace

std::string summary_html(const ojson& summary) {
  const ojson& axes = summary["axes"];
  const ojson& cells = summary["cells"];
  const ojson& runs = summary["runs"];
  const std::string name = summary["sweep"]["name"].get<std::string>();
  std::string body = "<h1>Sweep " + html::escape(name) + "</h1>\n";
  body += "<p>Base scenario <code>" + html::escape(summary["sweep"]["scenario"].get<std::string>()) + "</code> (sha256 <code>" +
          html::escape(summary["sweep"]["scenario_sha256"].get<std::string>().substr(0, 12)) + "…</code>), " +
          std::to_string(runs["total"].get<std::size_t>()) + " runs: " + std::to_string(runs["ok"].get<std::size_t>()) + " ok, " +
          std::to_string(runs["failed"].get<std::size_t>()) + " failed, " +
          std::to_string(runs["total"].get<std::size_t>() - runs["finished"].get<std::size_t>()) + " not run. Seeds: " +
          html::escape(summary["seeds"].dump()) + ".</p>\n";
  body += "<ul>\n";
  for (const auto& a : axes)
    body += "<li>axis <code>" + html::escape(a["pointer"].get<std::string>()) + "</code>: " + html::escape(a["values"].dump()) + "</li>\n";
  body += "</ul>\n";

  // The x axis is the first sweep axis: numeric if every value is a number, categorical otherwise.
  std::vector<std::string> categories;
  bool numeric_x = !axes.empty();
  if (!axes.empty()) {
    for (const auto& v : axes[0]["values"]) {
      categories.push_back(html::value_text(v));
      numeric_x = numeric_x && v.is_number();
    }
  } else {
    categories.push_back("all runs");
  }
  const std::string x_pointer = axes.empty() ? "" : axes[0]["pointer"].get<std::string>();
  // One series per combination of the other axes, in cell order.
  auto series_key = [&](const ojson& cell) {
    std::string key;
    for (std::size_t i = 1; i < axes.size(); ++i) {
      const std::string p = axes[i]["pointer"].get<std::string>();
      // The pointer's last step names the value well enough in a legend (the table has it whole).
      key += (key.empty() ? "" : ", ") + p.substr(p.rfind('/') + 1) + " = " + html::value_text(cell["overrides"][p]);
    }
    return key.empty() ? std::string("mean ± stderr") : key;
  };
  auto x_of = [&](const ojson& cell) {
    if (axes.empty()) return 0.0;
    const ojson& v = cell["overrides"][x_pointer];
    if (numeric_x) return v.get<double>();
    const auto& values = axes[0]["values"];
    for (std::size_t i = 0; i < values.size(); ++i)
      if (values[i] == v) return static_cast<double>(i);
    return 0.0;
  };

  body += "<h2>Metrics against " + html::escape(axes.empty() ? std::string("the seeds") : x_pointer) + "</h2>\n";
  std::vector<std::string> constant;
  for (const auto& metric : summary["metrics"]) {
    const std::string m = metric.get<std::string>();
    if (const auto value = constant_metric(summary, m)) {  // a flat line says nothing a sentence does not
      constant.push_back("<code>" + html::escape(m) + "</code> = " + html::number(*value));
      continue;
    }
    svg::XYPlot plot;
    plot.title = m;
    plot.x_label = axes.empty() || unit_of(x_pointer).empty() ? x_pointer : x_pointer + " (" + unit_of(x_pointer) + ")";
    const std::string unit = unit_of(m);
    plot.y_label = unit.empty() ? m : m + " (" + unit + ")";
    if (!numeric_x) plot.x_categories = categories;
    std::map<std::string, std::size_t> index;
    for (const auto& cell : cells) {
      const std::string key = series_key(cell);
      if (!index.count(key)) {
        index[key] = plot.series.size();
        plot.series.push_back({key, {}, {}, {}});
      }
      auto& s = plot.series[index[key]];
      const ojson& st = cell["metrics"][m];
      s.x.push_back(x_of(cell));
      s.y.push_back(number_or_nan(st["mean"]));
      s.error.push_back(number_or_nan(st["stderr"]));
    }
    body += "<figure>" + svg::xy_plot(plot) + "<figcaption>Mean of " + html::escape(m) +
            " over the seeds of each cell; error bars: ± one standard error.</figcaption></figure>\n";
  }

  if (!constant.empty()) {
    body += "<p>Not plotted, the same in every run: ";
    for (std::size_t i = 0; i < constant.size(); ++i) body += (i ? "; " : "") + constant[i];
    body += ".</p>\n";
  }
  body += "<h2>Cells</h2>\n";
  std::string table = "<div class=\"wide\"><table><thead><tr><th>cell</th>";
  for (const auto& a : axes) table += "<th>" + html::escape(a["pointer"].get<std::string>()) + "</th>";
  table += "<th>runs ok</th><th>distinct trace hashes</th>";
  for (const auto& metric : summary["metrics"])
    table += "<th>" + html::escape(metric.get<std::string>()) + " mean</th><th>std</th><th>stderr</th>";
  table += "</tr></thead><tbody>\n";
  for (const auto& cell : cells) {
    table += "<tr><td class=\"num\">" + cell["cell"].dump() + "</td>";
    for (const auto& a : axes) table += "<td>" + html::escape(html::value_text(cell["overrides"][a["pointer"].get<std::string>()])) + "</td>";
    table += "<td class=\"num\">" + cell["ok"].dump() + " / " + cell["runs"].dump() + "</td><td class=\"num\">" +
             cell["distinct_trace_hashes"].dump() + "</td>";
    for (const auto& metric : summary["metrics"]) {
      const ojson& st = cell["metrics"][metric.get<std::string>()];
      table += cell_number(st["mean"]) + cell_number(st["std"]) + cell_number(st["stderr"]);
    }
    table += "</tr>\n";
  }
  body += table + "</tbody></table></div>\n";
  body += "<p class=\"muted\">std: sample standard deviation (n − 1) over the seeds of a cell; stderr = std / √n. "
          "Written by mite sweep; the same numbers are in summary.json and summary.csv.</p>\n";
  return html::page("mite sweep " + name, body);
}

}  // namespace mite::scenarios
