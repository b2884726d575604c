#include "scenarios/report/svg_plots.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>

#include "scenarios/report/html_page.hpp"

namespace mite::scenarios::svg {
namespace {

constexpr double kWidth = 640, kHeight = 360;
constexpr double kLeft = 72, kRight = 170, kTop = 34, kBottom = 52;  // kRight leaves room for the legend

std::string f(double v) { return html::number(v, 6); }

struct Scale {
  double lo, hi;  // data range
  double from, to;  // pixel range
  double operator()(double v) const { return hi == lo ? (from + to) / 2 : from + (v - lo) / (hi - lo) * (to - from); }
};

// Round tick steps (1, 2, 5 x 10^k) covering [lo, hi] with about `target` ticks; widens the
// range to whole steps so the data never touches the frame.
std::vector<double> nice_ticks(double& lo, double& hi, int target = 5) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    const double pad = lo == 0 ? 1 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  std::vector<double> ticks;
  for (int i = 0; lo + i * step <= hi + step * 1e-9 && i < 100; ++i) {
    double t = lo + i * step;
    if (std::abs(t) < step * 1e-9) t = 0;
    ticks.push_back(t);
  }
  return ticks;
}

// Round ticks (as nice_ticks) inside a range that must not change (an equal-aspect plot's): at
// least three, with a finer step when the round one leaves fewer inside.
std::vector<double> ticks_within(double lo, double hi, int target = 5) {
  std::vector<double> ticks;
  for (int t = target; t <= 8 * target && ticks.size() < 3; t *= 2) {
    double a = lo, b = hi;
    const std::vector<double> widened = nice_ticks(a, b, t);
    const double step = widened.size() >= 2 ? widened[1] - widened[0] : 1.0;
    ticks.clear();
    for (double v : widened)
      if (v >= lo - step * 1e-9 && v <= hi + step * 1e-9) ticks.push_back(v);
  }
  return ticks;
}

// A log10 axis over whole decades covering the positive values; 0 and negatives have no place on it.
struct Decades {
  int lo = -1, hi = 0;
};
Decades decades_of(const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (double v : values)
    if (std::isfinite(v) && v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  if (hi == 0) return {};
  // The axis starts below the smallest value, so that even its bar has a length.
  Decades d{static_cast<int>(std::ceil(std::log10(lo))) - 1, static_cast<int>(std::ceil(std::log10(hi)))};
  if (d.hi == d.lo) ++d.hi;
  return d;
}
std::string decade_label(int exponent) {
  if (exponent >= -2 && exponent <= 3) return html::number(std::pow(10.0, exponent));
  return "1e" + std::to_string(exponent);
}

std::string open_svg(const std::string& title, double height = kHeight) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" + f(kWidth) + "\" height=\"" + f(height) +
         "\" viewBox=\"0 0 " + f(kWidth) + " " + f(height) + "\" role=\"img\" aria-label=\"" + html::escape(title) +
         "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n"
         "<text x=\"" + f(kWidth / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">" +
         html::escape(title) + "</text>\n";
}

std::string text(double x, double y, const std::string& s, const std::string& anchor, const std::string& extra = "") {
  return "<text x=\"" + f(x) + "\" y=\"" + f(y) + "\" text-anchor=\"" + anchor + "\"" + extra + ">" + html::escape(s) +
         "</text>\n";
}

std::string line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1) {
  return "<line x1=\"" + f(x1) + "\" y1=\"" + f(y1) + "\" x2=\"" + f(x2) + "\" y2=\"" + f(y2) + "\" stroke=\"" + stroke +
         "\" stroke-width=\"" + f(width) + "\"/>\n";
}

// Tick labels with as many decimals as the step needs, so close ticks never print alike.
std::string tick_label(double value, double step) {
  if (std::abs(value) >= 1e6 || step < 1e-6 || step <= 0) return f(value);
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

double step_of(const std::vector<double>& ticks) { return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0; }

// Frame, grid, tick labels and axis titles. `x_categories` replaces numeric x tick labels.
std::string axes(const Scale& sx, const Scale& sy, const std::vector<double>& x_ticks, const std::vector<double>& y_ticks,
                 const std::vector<std::string>& x_categories, const std::string& x_label, const std::string& y_label) {
  std::string out;
  for (double t : y_ticks) {
    out += line(sx.from, sy(t), sx.to, sy(t), "#e4e4e4");
    out += text(sx.from - 6, sy(t) + 4, tick_label(t, step_of(y_ticks)), "end");
  }
  if (x_categories.empty()) {
    for (double t : x_ticks) {
      out += line(sx(t), sy.from, sx(t), sy.to, "#e4e4e4");
      out += text(sx(t), sy.from + 16, tick_label(t, step_of(x_ticks)), "middle");
    }
  } else {
    for (std::size_t i = 0; i < x_categories.size(); ++i)
      out += text(sx(static_cast<double>(i)), sy.from + 16, x_categories[i], "middle");
  }
  out += "<rect x=\"" + f(sx.from) + "\" y=\"" + f(sy.to) + "\" width=\"" + f(sx.to - sx.from) + "\" height=\"" +
         f(sy.from - sy.to) + "\" fill=\"none\" stroke=\"#555\"/>\n";
  out += text((sx.from + sx.to) / 2, kHeight - 10, x_label, "middle");
  out += text(16, (sy.from + sy.to) / 2, y_label, "middle",
              " transform=\"rotate(-90 16 " + f((sy.from + sy.to) / 2) + ")\"");
  return out;
}

enum class Key { line, square, dot };

// `colours` empty: the palette's, in order.
std::string legend(const std::vector<std::string>& labels, Key key, const std::vector<std::string>& colours = {}) {
  std::string out;
  for (std::size_t i = 0; i < labels.size() && i < 16; ++i) {
    const double y = kTop + 8 + 16 * static_cast<double>(i);
    const double x = kWidth - kRight + 14;
    const std::string c = i < colours.size() ? colours[i] : colour(i);
    if (key == Key::square)
      out += "<rect x=\"" + f(x) + "\" y=\"" + f(y - 8) + "\" width=\"10\" height=\"10\" fill=\"" + c + "\"/>\n";
    else if (key == Key::dot)
      out += "<circle cx=\"" + f(x + 6) + "\" cy=\"" + f(y - 3) + "\" r=\"4\" fill=\"" + c + "\"/>\n";
    else
      out += line(x, y - 3, x + 12, y - 3, c, 2);
    std::string label = labels[i];
    if (label.size() > 24) label = label.substr(0, 23) + "…";
    out += text(x + 16, y + 1, label, "start");
  }
  return out;
}

}  // namespace

std::string colour(std::size_t i) {
  static const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                  "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return palette[i % 10];
}

std::string xy_plot(const XYPlot& plot) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const auto& s : plot.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double e = i < s.error.size() && std::isfinite(s.error[i]) ? s.error[i] : 0.0;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i] - e);
      yhi = std::max(yhi, s.y[i] + e);
    }
  std::vector<double> x_ticks, y_ticks;
  if (plot.equal_aspect && plot.x_categories.empty() && std::isfinite(xlo) && std::isfinite(ylo)) {
    // Widen the narrower range so one metre is as long on both axes, with a margin of 5 % of
    // the larger extent; the ticks then fall inside the ranges, which must not be rounded again.
    const double px_w = kWidth - kLeft - kRight, px_h = kHeight - kTop - kBottom;
    double per_px = std::max((xhi - xlo) / px_w, (yhi - ylo) / px_h) * 1.1;
    if (per_px == 0) per_px = 1.0 / px_w;
    const double xc = (xlo + xhi) / 2, yc = (ylo + yhi) / 2;
    xlo = xc - per_px * px_w / 2, xhi = xc + per_px * px_w / 2;
    ylo = yc - per_px * px_h / 2, yhi = yc + per_px * px_h / 2;
    x_ticks = ticks_within(xlo, xhi);
    y_ticks = ticks_within(ylo, yhi, 4);
  } else {
    if (plot.x_categories.empty()) {
      x_ticks = nice_ticks(xlo, xhi);
    } else {
      xlo = -0.5;
      xhi = static_cast<double>(plot.x_categories.size()) - 0.5;
    }
    y_ticks = nice_ticks(ylo, yhi);
  }
  const Scale sx{xlo, xhi, kLeft, kWidth - kRight};
  const Scale sy{ylo, yhi, kHeight - kBottom, kTop};
  std::string out = open_svg(plot.title);
  out += axes(sx, sy, x_ticks, y_ticks, plot.x_categories, plot.x_label, plot.y_label);
  std::vector<std::string> labels, colours;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const auto& s = plot.series[k];
    labels.push_back(s.label);
    const std::string c = s.colour.empty() ? colour(k) : s.colour;
    colours.push_back(c);
    std::string points;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double px = sx(s.x[i]), py = sy(s.y[i]);
      points += f(px) + "," + f(py) + " ";
      if (i < s.error.size() && std::isfinite(s.error[i]) && s.error[i] > 0) {
        const double lo = sy(s.y[i] - s.error[i]), hi = sy(s.y[i] + s.error[i]);
        out += "<g class=\"error-bar\">" + line(px, lo, px, hi, c) + line(px - 4, lo, px + 4, lo, c) +
               line(px - 4, hi, px + 4, hi, c) + "</g>\n";
      }
      if (plot.markers)
        out += "<circle cx=\"" + f(px) + "\" cy=\"" + f(py) + "\" r=\"" + f(s.marker_radius_px) + "\" fill=\"" + c + "\"><title>" +
               html::escape(s.label + ": (" + f(s.x[i]) + ", " + f(s.y[i]) + ")") + "</title></circle>\n";
    }
    if (plot.lines && !points.empty())
      out += "<polyline fill=\"none\" stroke=\"" + c + "\" stroke-width=\"1.5\" points=\"" + points + "\"><title>" +
             html::escape(s.label) + "</title></polyline>\n";
  }
  out += legend(labels, plot.lines ? Key::line : Key::dot, colours);
  return out + "</svg>\n";
}

std::string stacked_area(const StackedArea& plot) {
  const std::size_t n = plot.x.size();
  std::vector<double> top(n, 0.0);
  double ymax = 0;
  for (const auto& layer : plot.layers)
    for (std::size_t i = 0; i < n && i < layer.size(); ++i) {
      top[i] += std::max(0.0, layer[i]);
      ymax = std::max(ymax, top[i]);
    }
  double xlo = n ? plot.x.front() : 0, xhi = n ? plot.x.back() : 1, ylo = 0, yhi = ymax;
  const std::vector<double> x_ticks = nice_ticks(xlo, xhi);
  const std::vector<double> y_ticks = nice_ticks(ylo, yhi);
  const Scale sx{xlo, xhi, kLeft, kWidth - kRight};
  const Scale sy{ylo, yhi, kHeight - kBottom, kTop};
  std::string out = open_svg(plot.title);
  out += axes(sx, sy, x_ticks, y_ticks, {}, plot.x_label, plot.y_label);
  std::vector<double> base(n, 0.0);
  for (std::size_t k = 0; k < plot.layers.size(); ++k) {
    const auto& layer = plot.layers[k];
    std::vector<double> upper = base;
    for (std::size_t i = 0; i < n && i < layer.size(); ++i) upper[i] += std::max(0.0, layer[i]);
    std::string points;
    for (std::size_t i = 0; i < n; ++i) points += f(sx(plot.x[i])) + "," + f(sy(upper[i])) + " ";
    for (std::size_t i = n; i-- > 0;) points += f(sx(plot.x[i])) + "," + f(sy(base[i])) + " ";
    if (n > 0)
      out += "<polygon class=\"area\" fill=\"" + colour(k) + "\" fill-opacity=\"0.75\" stroke=\"" + colour(k) +
             "\" points=\"" + points + "\"><title>" + html::escape(plot.layer_labels[k]) + "</title></polygon>\n";
    base = upper;
  }
  out += legend(plot.layer_labels, Key::square);
  return out + "</svg>\n";
}

std::string grouped_bars(const GroupedBars& plot) {
  std::vector<double> all;
  for (const auto& row : plot.values) all.insert(all.end(), row.begin(), row.end());
  const double categories = static_cast<double>(std::max<std::size_t>(1, plot.categories.size()));
  const Scale sx{-0.5, categories - 0.5, kLeft, kWidth - kRight};
  std::string out = open_svg(plot.title);
  // On a log axis a bar starts at the bottom decade; values of 0 get no bar (their title still says 0).
  const Decades d = decades_of(all);
  double ylo = 0, yhi = 0;
  for (double v : all)
    if (std::isfinite(v)) ylo = std::min(ylo, v), yhi = std::max(yhi, v);
  std::vector<double> y_ticks;
  Scale sy{0, 1, kHeight - kBottom, kTop};
  if (plot.log_scale) {
    sy = Scale{static_cast<double>(d.lo), static_cast<double>(d.hi), kHeight - kBottom, kTop};
    for (int e = d.lo; e <= d.hi; ++e) {
      out += line(sx.from, sy(e), sx.to, sy(e), "#e4e4e4");
      out += text(sx.from - 6, sy(e) + 4, decade_label(e), "end");
    }
    out += axes(sx, sy, {}, {}, plot.categories, "", plot.y_label);
  } else {
    y_ticks = nice_ticks(ylo, yhi);
    sy = Scale{ylo, yhi, kHeight - kBottom, kTop};
    out += axes(sx, sy, {}, y_ticks, plot.categories, "", plot.y_label);
  }
  auto y_of = [&](double v) { return plot.log_scale ? sy(std::log10(v)) : sy(v); };
  const double group_px = (sx.to - sx.from) / categories * 0.8;
  const double bar_px = group_px / static_cast<double>(std::max<std::size_t>(1, plot.bar_labels.size()));
  for (std::size_t c = 0; c < plot.values.size(); ++c)
    for (std::size_t b = 0; b < plot.values[c].size(); ++b) {
      const double v = plot.values[c][b];
      if (!std::isfinite(v) || (plot.log_scale && v <= 0)) continue;
      const double x = sx(static_cast<double>(c)) - group_px / 2 + bar_px * static_cast<double>(b);
      const double y0 = plot.log_scale ? sy.from : sy(0), y1 = y_of(v);
      out += "<rect class=\"bar\" x=\"" + f(x) + "\" y=\"" + f(std::min(y0, y1)) + "\" width=\"" + f(bar_px * 0.9) +
             "\" height=\"" + f(std::abs(y1 - y0)) + "\" fill=\"" + colour(b) + "\"><title>" +
             html::escape(plot.categories[c] + " " + plot.bar_labels[b] + ": " + f(v)) + "</title></rect>\n";
    }
  out += legend(plot.bar_labels, Key::square);
  return out + "</svg>\n";
}

std::string horizontal_bars(const HorizontalBars& plot) {
  const double row = 18;
  const double bars_bottom = kTop + row * static_cast<double>(plot.labels.size());
  const double height = bars_bottom + 44;  // tick labels and the axis title below the bars
  const double label_px = 230, from = label_px, to = kWidth - 100;
  const Decades d = decades_of(plot.values);
  double hi = 0;
  for (double v : plot.values)
    if (std::isfinite(v)) hi = std::max(hi, v);
  double lo = 0;
  std::vector<double> ticks;
  if (!plot.log_scale) ticks = nice_ticks(lo, hi);
  const Scale sx = plot.log_scale ? Scale{static_cast<double>(d.lo), static_cast<double>(d.hi), from, to} : Scale{lo, hi, from, to};
  auto x_of = [&](double v) { return plot.log_scale ? (v > 0 ? sx(std::log10(v)) : from) : sx(v); };
  std::string out = open_svg(plot.title, height);
  // Grid and tick labels first, so the bars draw over them.
  if (plot.log_scale)
    for (int e = d.lo; e <= d.hi; ++e) {
      out += line(sx(e), kTop, sx(e), bars_bottom, "#e4e4e4");
      out += text(sx(e), bars_bottom + 14, decade_label(e), "middle");
    }
  else
    for (double t : ticks) {
      out += line(sx(t), kTop, sx(t), bars_bottom, "#e4e4e4");
      out += text(sx(t), bars_bottom + 14, tick_label(t, step_of(ticks)), "middle");
    }
  out += line(from, bars_bottom, to, bars_bottom, "#555");
  out += text((from + to) / 2, bars_bottom + 34, plot.x_label, "middle");
  for (std::size_t i = 0; i < plot.labels.size(); ++i) {
    const double y = kTop + row * static_cast<double>(i);
    const double v = i < plot.values.size() && std::isfinite(plot.values[i]) ? plot.values[i] : 0.0;
    std::string label = plot.labels[i];
    if (label.size() > 36) label = label.substr(0, 35) + "…";
    out += text(label_px - 6, y + 12, label, "end");
    const double end = x_of(v);
    out += "<rect class=\"bar\" x=\"" + f(from) + "\" y=\"" + f(y + 2) + "\" width=\"" + f(std::max(0.5, end - from)) +
           "\" height=\"" + f(row - 4) + "\" fill=\"" + colour(0) + "\"><title>" + html::escape(plot.labels[i] + ": " + f(v) + " " + plot.unit) +
           "</title></rect>\n";
    out += text(end + 4, y + 12, f(v) + " " + plot.unit, "start");
  }
  return out + "</svg>\n";
}

}  // namespace mite::scenarios::svg
