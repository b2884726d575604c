// report.html from a run folder: its sections appear when the report has the data and are
// left out when not; `mite report` rebuilds it byte for byte and refuses a folder without a report.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenarios/report/report_html.hpp"
#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

TEST(ReportHtml, CameraAndNavigationRunShowsEverySection) {
  const std::string out = make_temp_dir("report_vo") + "/run";
  const auto run = run_process({MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/visual_odometry.json",
                                "--out", out, "--frames", "3", "--set", "/duration_s=1"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto r = run_process({MITE_BINARY, "report", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = read_text_file(out + "/report.html");
  const auto report = nlohmann::json::parse(read_text_file(out + "/report.json"));
  for (const std::string& must : {std::string("Provenance"), report["trace_hash"].get<std::string>(),
                                  report["scenario"]["sha256"].get<std::string>(), std::string("Energy over time, stacked by category"),
                                  std::string("Energy per component"), std::string("Tasks: on board vs offload"),
                                  std::string("Navigation"), std::string("Camera path seen from above"), std::string("vo truth"),
                                  std::string("vo estimate, raw"), std::string("vo estimate, aligned"), std::string("llvmpipe")})
    EXPECT_NE(html.find(must), std::string::npos) << must;
  EXPECT_EQ(count(html, "data:image/png;base64,"), 3u) << "one thumbnail per written frame";
  EXPECT_GE(count(html, "<svg"), 5u);
  EXPECT_EQ(count(html, "<script"), 0u);
  EXPECT_EQ(count(html, "http://") - count(html, "http://www.w3.org/2000/svg"), 0u) << "the page loads nothing";
  EXPECT_EQ(html.find("Classification"), std::string::npos) << "the report has no classification: no section";

  // Rebuilt from the same files: the same bytes.
  fs::remove(out + "/report.html");
  ASSERT_EQ(run_process({MITE_BINARY, "report", out}).exit_code, 0);
  EXPECT_EQ(read_text_file(out + "/report.html"), html);
}

TEST(ReportHtml, RunWithoutCameraLeavesItsSectionsOut) {
  const std::string out = make_temp_dir("report_plain") + "/run";
  ASSERT_EQ(run_process({MITE_BINARY, "run", sweep_data("lossy_link.json"), "--out", out}).exit_code, 0);
  ASSERT_EQ(run_process({MITE_BINARY, "report", out}).exit_code, 0);
  const std::string html = read_text_file(out + "/report.html");
  EXPECT_NE(html.find("Tasks: on board vs offload"), std::string::npos);
  EXPECT_NE(html.find("<rect class=\"bar\""), std::string::npos);
  EXPECT_NE(html.find("Battery remaining"), std::string::npos);
  EXPECT_EQ(html.find("<h3>Camera</h3>"), std::string::npos);
  EXPECT_EQ(html.find("Navigation"), std::string::npos);
  EXPECT_NE(html.find("none (no camera)"), std::string::npos);
}

// Fields of robots[].classification render without a code change: scalars in a table, the
// confusion matrix as a matrix table.
TEST(ReportHtml, ClassificationFieldsAndConfusionMatrixAreShown) {
  const auto report = nlohmann::json::parse(R"({"schema": "mite.report/1", "scenario": {"name": "cards"},
    "robots": [{"name": "rig", "kind": "rig", "classification": [
      {"task": "classify", "accuracy": 0.875, "frames_classified": 8, "confusion": [[4, 1], [0, 3]]}]}]})");
  const std::string html = scenarios::report_html(report, make_temp_dir("report_cls"));
  EXPECT_NE(html.find("<h3>Classification</h3>"), std::string::npos);
  EXPECT_NE(html.find("<td>classify/accuracy</td><td>0.875</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<code>classify/confusion</code>"), std::string::npos) << html;
  // Without class names, the classes are numbered.
  EXPECT_NE(html.find("<tr><th>0</th><td class=\"num\""), std::string::npos) << html;
  EXPECT_NE(html.find("<tr><th>1</th>"), std::string::npos) << html;
}

// The SVG element <svg ... aria-label="TITLE" ...> ... </svg> of a page, or "".
std::string svg_titled(const std::string& html, const std::string& title) {
  const std::size_t at = html.find("aria-label=\"" + title + "\"");
  if (at == std::string::npos) return "";
  const std::size_t start = html.rfind("<svg", at), end = html.find("</svg>", at);
  return html.substr(start, end - start);
}

// Pixel -> data along one axis, from the first and last numeric tick label.
struct AxisMap {
  double p0 = 0, v0 = 0, p1 = 1, v1 = 1;
  double operator()(double px) const { return v0 + (px - p0) * (v1 - v0) / (p1 - p0); }
  double per_px() const { return std::abs((v1 - v0) / (p1 - p0)); }
};

// What a reader of the plot sees: the extent, in metres by the axes' tick labels, of the
// polyline titled `series`.
struct Extent {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  void add(double x, double y) { xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y); }
};

TEST(ReportHtml, NavigationPlotsTheGroundPlaneAtEqualScale) {
  const std::string out = make_temp_dir("report_ground") + "/run";
  const auto run = run_process({MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/visual_odometry.json", "--out", out,
                                "--trace", "--set", "/duration_s=2", "--set", "/robots/0/camera/rate_hz=10"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string svg = svg_titled(read_text_file(out + "/report.html"), "Camera path seen from above: truth vs estimate");
  ASSERT_FALSE(svg.empty());
  EXPECT_NE(svg.find("world x (m)"), std::string::npos);
  EXPECT_NE(svg.find("world y (m)"), std::string::npos);

  // The axes, from their tick labels: x ticks sit under the frame (y = 324), y ticks left of it.
  AxisMap mx, my;
  std::vector<std::pair<double, double>> x_ticks, y_ticks;  // (pixel, value)
  const std::regex tick(R"re(<text x="([-0-9.e]+)" y="([-0-9.e]+)" text-anchor="(middle|end)">(-?[0-9.]+)</text>)re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tick); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    if (m[3] == "middle" && std::stod(m[2]) == 324) x_ticks.push_back({std::stod(m[1]), std::stod(m[4])});
    if (m[3] == "end") y_ticks.push_back({std::stod(m[2]) - 4, std::stod(m[4])});
  }
  ASSERT_GE(x_ticks.size(), 2u) << svg;
  ASSERT_GE(y_ticks.size(), 2u) << svg;
  mx = {x_ticks.front().first, x_ticks.front().second, x_ticks.back().first, x_ticks.back().second};
  my = {y_ticks.front().first, y_ticks.front().second, y_ticks.back().first, y_ticks.back().second};
  // Pixel positions are printed to 6 significant digits: equal to that.
  EXPECT_NEAR(mx.per_px(), my.per_px(), 1e-5 * mx.per_px()) << "one metre is as long on both axes";

  const std::regex polyline(R"re(<polyline [^>]*points="([^"]*)"><title>vo truth</title>)re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, polyline)) << svg;
  Extent plotted;
  std::istringstream points(m[1].str());
  for (std::string point; points >> point;) {
    const auto comma = point.find(',');
    plotted.add(mx(std::stod(point.substr(0, comma))), my(std::stod(point.substr(comma + 1))));
  }

  // The truth from the trace: the rig's body (its camera sits at the body origin) at each frame's time.
  std::map<long long, int> frame_times;
  std::istringstream csv(read_text_file(out + "/trajectory_rig_vo.csv"));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) frame_times[std::llround(std::stod(line.substr(line.find(',') + 1)) * 1e9)] = 1;
  ASSERT_EQ(frame_times.size(), 21u);  // 10 Hz from t = 0 to 2 s inclusive
  Extent truth;
  std::istringstream trace(read_text_file(out + "/trace.jsonl"));
  std::size_t matched = 0;
  while (std::getline(trace, line)) {
    const auto record = nlohmann::json::parse(line);
    if (record["kind"] != "state" || record["source"] != "rig" || !frame_times.count(record["t_ns"].get<long long>())) continue;
    truth.add(record["values"][0].get<double>(), record["values"][1].get<double>());
    ++matched;
  }
  ASSERT_EQ(matched, frame_times.size());
  EXPECT_GT(truth.xhi - truth.xlo, 0.5) << "the rig drives along world x";
  const double px = mx.per_px();  // the plot's resolution: coordinates are printed to 1e-3 px or better
  EXPECT_NEAR(plotted.xlo, truth.xlo, px);
  EXPECT_NEAR(plotted.xhi, truth.xhi, px);
  EXPECT_NEAR(plotted.ylo, truth.ylo, px);
  EXPECT_NEAR(plotted.yhi, truth.yhi, px);
}

TEST(ReportHtml, EnergyCategoriesAreInTheDocumentedOrder) {
  const auto report = nlohmann::json::parse(R"({"schema": "mite.report/1", "robots": [{"name": "r", "energy": {"total_j": 15,
    "by_category": {"actuation": 4, "compute": 1, "idle": 5, "radio": 3, "sensing": 2}}}]})");
  const std::string html = scenarios::report_html(report, make_temp_dir("report_order"));
  std::vector<std::size_t> at;
  for (const char* c : {"<td>compute</td>", "<td>sensing</td>", "<td>radio</td>", "<td>actuation</td>", "<td>idle</td>"}) {
    at.push_back(html.find(c));
    ASSERT_NE(at.back(), std::string::npos) << c;
  }
  EXPECT_TRUE(std::is_sorted(at.begin(), at.end())) << "docs/ENERGY.md's order: compute, sensing, radio, actuation, idle";
}

// A component 1e6 times smaller than the largest still gets a visible bar, every bar has its
// own label, and the value axis says its unit.
TEST(ReportHtml, ComponentBarsUseALogScaleWithOneLabelEach) {
  const auto report = nlohmann::json::parse(R"({"schema": "mite.report/1", "robots": [{"name": "r", "energy": {"total_j": 0.1,
    "by_category": {"compute": 1.11e-7, "sensing": 0.1}, "components": [
      {"category": "compute", "component": "vo", "count": 100, "unit": "mac_fp32", "joules": 1e-7},
      {"category": "compute", "component": "vo", "count": 10, "unit": "elementwise_op", "joules": 1e-8},
      {"category": "compute", "component": "vo", "count": 1, "unit": "comparison", "joules": 1e-9},
      {"category": "sensing", "component": "imu", "count": 1, "unit": "ns", "joules": 0.1}]}}]})");
  const std::string html = scenarios::report_html(report, make_temp_dir("report_bars"));
  const std::string svg = svg_titled(html, "Energy per component (log scale)");
  ASSERT_FALSE(svg.empty()) << html;
  EXPECT_NE(svg.find("energy (J, log scale)"), std::string::npos);
  for (const char* label : {">compute/vo (mac_fp32)<", ">compute/vo (elementwise_op)<", ">compute/vo (comparison)<", ">sensing/imu (ns)<"})
    EXPECT_EQ(count(svg, label), 1u) << label;
  const std::regex bar(R"re(<rect class="bar" x="[-0-9.e]+" y="[-0-9.e]+" width="([-0-9.e]+)")re");
  std::vector<double> widths;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), bar); it != std::sregex_iterator(); ++it) widths.push_back(std::stod((*it)[1]));
  ASSERT_EQ(widths.size(), 4u);
  EXPECT_GE(*std::min_element(widths.begin(), widths.end()), 20.0) << "the smallest bar is visible";
}

TEST(ReportHtml, ConfusionMatrixNamesItsClassesAndAxes) {
  const auto report = nlohmann::json::parse(R"({"schema": "mite.report/1", "robots": [{"name": "r", "classification": [
      {"task": "classify", "accuracy": 0.875, "classes": ["boot", "shirt"], "confusion": [[4, 1], [0, 3]]}]}]})");
  const std::string html = scenarios::report_html(report, make_temp_dir("report_confusion"));
  EXPECT_NE(html.find("rows are the true class, columns the predicted class"), std::string::npos) << html;
  EXPECT_NE(html.find("<th>true \\ predicted</th><th>boot</th><th>shirt</th>"), std::string::npos) << html;
  EXPECT_NE(html.find("<tr><th>boot</th><td class=\"num\""), std::string::npos) << html;
  EXPECT_NE(html.find("<tr><th>shirt</th>"), std::string::npos) << html;
  EXPECT_EQ(html.find("classify/classes"), std::string::npos) << "the names are in the matrix, not a row of their own";
}

TEST(ReportHtml, FolderWithoutAReportIsRefused) {
  const std::string dir = make_temp_dir("report_empty");
  const auto r = run_process({MITE_BINARY, "report", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir + ": no report.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
}

TEST(ReportHtml, ReportOfAnotherKindIsRefusedByItsSchema) {
  const std::string dir = make_temp_dir("report_schema");
  std::ofstream(dir + "/report.json") << R"({"schema": "something/2"})";
  const auto r = run_process({MITE_BINARY, "report", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/schema: expected \"mite.report/N\", got \"something/2\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
}

}  // namespace
}  // namespace mite::testing
