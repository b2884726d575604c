#pragma once
// Inline SVG charts for mite's HTML pages: line/point plots with optional error bars, stacked
// areas, grouped bars and horizontal bars. Output depends only on the data (fixed size, fixed
// palette, fixed number formatting), so the same data gives the same bytes.
#include <string>
#include <vector>

namespace mite::scenarios::svg {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> error;  // empty, or one half-height of an error bar per point
  double marker_radius_px = 3;
  std::string colour = "";  // empty: the palette's colour of the series' index
};

struct XYPlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  // When non-empty, x values are indices into these labels (a categorical axis).
  std::vector<std::string> x_categories;
  bool lines = true;
  bool markers = true;
  bool equal_aspect = false;  // same scale on both axes (trajectories)
};
std::string xy_plot(const XYPlot& plot);

struct StackedArea {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<double> x;
  std::vector<std::string> layer_labels;
  std::vector<std::vector<double>> layers;  // one per label, each as long as x; non-negative
};
std::string stacked_area(const StackedArea& plot);

struct GroupedBars {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;     // one group of bars per category
  std::vector<std::string> bar_labels;     // the bars of every group (legend)
  std::vector<std::vector<double>> values;  // values[category][bar]
  bool log_scale = false;  // decades on the y axis: values spanning orders of magnitude all stay visible
};
std::string grouped_bars(const GroupedBars& plot);

struct HorizontalBars {
  std::string title;
  std::string unit;     // printed after each bar's value
  std::string x_label;  // the value axis' title, with its unit
  std::vector<std::string> labels;
  std::vector<double> values;  // non-negative
  bool log_scale = false;  // decades on the value axis
};
std::string horizontal_bars(const HorizontalBars& plot);

// The i-th colour of the fixed palette.
std::string colour(std::size_t i);

}  // namespace mite::scenarios::svg
