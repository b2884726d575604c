// report.html and summary.html as a browser shows them: headless Chromium (Debian `chromium`,
// installed by scripts/install-deps.sh) takes a screenshot of each, and its DOM dump and log
// show the plots were parsed as SVG and no script or console error occurred.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/process.hpp"
#include "tests/sweep/sweep_test_support.hpp"

namespace mite::testing {
namespace {

namespace fs = std::filesystem;
const char* kChromium = "/usr/bin/chromium";

std::vector<std::string> chromium_args(const std::string& profile) {
  // The flags keep a headless, root, offline container from reaching the network or a GPU.
  return {"/usr/bin/timeout", "60", kChromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
          "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--user-data-dir=" + profile};
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// Screenshot, DOM and log of `page`; checks that the browser saw at least `min_svg` plots.
void check_in_chromium(const std::string& page, std::size_t min_svg) {
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing: run scripts/install-deps.sh (Debian package chromium)";
  const std::string dir = make_temp_dir("chromium");
  const std::string png = dir + "/shot.png";
  auto shot = chromium_args(dir + "/profile1");
  shot.push_back("--screenshot=" + png);
  shot.push_back("--window-size=1200,2000");
  shot.push_back("file://" + page);
  const auto s = run_process(shot);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const std::string image = read_text_file(png);
  ASSERT_GT(image.size(), 10000u) << "screenshot missing or blank";
  EXPECT_EQ(image.substr(1, 3), "PNG");

  auto dom = chromium_args(dir + "/profile2");
  dom.push_back("--dump-dom");
  dom.push_back("--enable-logging=stderr");
  dom.push_back("--v=0");
  dom.push_back("file://" + page);
  const auto d = run_process(dom);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  // Counted in the DOM the browser built, not in the file: a malformed SVG would not be there.
  EXPECT_GE(count(d.out, "<svg"), min_svg);
  EXPECT_GE(count(d.out, "</svg>"), min_svg);
  EXPECT_EQ(count(d.err, "CONSOLE"), 0u) << d.err;
  EXPECT_EQ(count(d.err, "Uncaught"), 0u) << d.err;
  EXPECT_EQ(count(d.err, "net::ERR"), 0u) << "the page must load nothing: " << d.err;
}

TEST(HtmlInChromium, ReportPageRendersWithItsPlots) {
  const std::string out = make_temp_dir("chromium_run") + "/run";
  ASSERT_EQ(run_process({MITE_BINARY, "run", std::string(MITE_SOURCE_DIR) + "/scenarios/examples/visual_odometry.json", "--out", out,
                         "--frames", "2", "--set", "/duration_s=1"})
                .exit_code,
            0);
  ASSERT_EQ(run_process({MITE_BINARY, "report", out}).exit_code, 0);
  check_in_chromium(out + "/report.html", 5);
}

TEST(HtmlInChromium, SummaryPageRendersWithItsPlots) {
  const std::string dir = make_temp_dir("chromium_sweep");
  std::ofstream(dir + "/sweep.json") << R"({"scenario": ")" << sweep_data("lossy_link.json")
                                     << R"(", "axes": [{"pointer": "/robots/0/radio/loss_probability", "values": [0, 0.3]}],
                                         "seeds": 2, "metrics": ["/robots/0/energy/total_j"]})";
  const auto r = run_process({MITE_BINARY, "sweep", dir + "/sweep.json", "--out", dir + "/out", "-j", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  check_in_chromium(dir + "/out/summary.html", 1);  // the energy metric; sim_time_s is the same in every run, not plotted
}

}  // namespace
}  // namespace mite::testing
