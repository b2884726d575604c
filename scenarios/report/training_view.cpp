#include "scenarios/report/training_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/image_codecs.hpp"
#include "scenarios/cli/progress.hpp"

namespace mite::scenarios {

std::string training_progress_text(const classify::EpochReport& so_far, std::int64_t batch, std::int64_t batches,
                                   std::int64_t epochs, std::int64_t batch_size) {
  const double batches_left = static_cast<double>((epochs - so_far.epoch) * batches + (batches - batch));
  const double eta = so_far.images_per_second > 0 ? batches_left * static_cast<double>(batch_size) / so_far.images_per_second : NAN;
  char buf[200];
  std::snprintf(buf, sizeof buf, "epoch %lld/%lld, batch %lld/%lld, loss %.4f, accuracy %.1f %%, %.0f images/s, ETA %s",
                static_cast<long long>(so_far.epoch), static_cast<long long>(epochs), static_cast<long long>(batch),
                static_cast<long long>(batches), so_far.loss, 100.0 * so_far.accuracy, so_far.images_per_second,
                format_duration(eta).c_str());
  return buf;
}

namespace {

struct EpochRow {
  double epoch, loss, train_accuracy, test_accuracy;
};

std::vector<EpochRow> read_training_csv(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot open (written by mite train)");
  std::string line;
  std::getline(in, line);
  if (line.rfind("epoch,learning_rate,train_loss,train_accuracy,test_accuracy", 0) != 0)
    throw std::runtime_error(csv.string() + ":1: not a mite training.csv header");
  std::vector<EpochRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) {
      char* end = nullptr;
      const double x = std::strtod(f.c_str(), &end);
      if (f.empty() || *end != '\0' || !std::isfinite(x))
        throw std::runtime_error(csv.string() + ":" + std::to_string(number) + ": \"" + f + "\" is not a finite number");
      v.push_back(x);
    }
    if (v.size() < 5) throw std::runtime_error(csv.string() + ":" + std::to_string(number) + ": expected 6 columns");
    rows.push_back({v[0], v[2], v[3], v[4]});
  }
  if (rows.empty()) throw std::runtime_error(csv.string() + ": no epochs");
  return rows;
}

// One panel: axes with the y range [lo, hi], epochs 1..last on x, and the given series.
struct Panel {
  cv::Rect area;
  double lo, hi, last_epoch;
  cv::Point at(double epoch, double value) const {
    const double fx = last_epoch > 1 ? (epoch - 1) / (last_epoch - 1) : 0.5;
    const double fy = hi > lo ? (value - lo) / (hi - lo) : 0.5;
    return {area.x + static_cast<int>(std::lround(fx * area.width)),
            area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  }
};

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);

void draw_axes(cv::Mat& image, const Panel& p, const std::string& title, const char* value_format) {
  for (int k = 0; k <= 4; ++k) {
    const double v = p.lo + (p.hi - p.lo) * k / 4.0;
    const cv::Point left = p.at(1, v), right(p.area.x + p.area.width, left.y);
    cv::line(image, left, right, kGrid, 1, cv::LINE_AA);
    char label[32];
    std::snprintf(label, sizeof label, value_format, v);
    cv::putText(image, label, {p.area.x - 48, left.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, kInk, 1, cv::LINE_AA);
  }
  cv::rectangle(image, p.area, kInk, 1);
  char first[16], last[16];
  std::snprintf(first, sizeof first, "1");
  std::snprintf(last, sizeof last, "%.0f", p.last_epoch);
  const int below = p.area.y + p.area.height + 16;
  cv::putText(image, first, {p.area.x - 3, below}, cv::FONT_HERSHEY_SIMPLEX, 0.35, kInk, 1, cv::LINE_AA);
  cv::putText(image, last, {p.area.x + p.area.width - 8, below}, cv::FONT_HERSHEY_SIMPLEX, 0.35, kInk, 1, cv::LINE_AA);
  cv::putText(image, "epoch", {p.area.x + p.area.width / 2 - 18, below + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  cv::putText(image, title, {p.area.x, p.area.y - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
}

void draw_series(cv::Mat& image, const Panel& p, const std::vector<EpochRow>& rows, double EpochRow::*field,
                 const cv::Scalar& colour) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const cv::Point here = p.at(rows[i].epoch, rows[i].*field);
    if (i > 0) cv::line(image, p.at(rows[i - 1].epoch, rows[i - 1].*field), here, colour, 2, cv::LINE_AA);
    cv::circle(image, here, 2, colour, cv::FILLED, cv::LINE_AA);
  }
}

// The range of the fields over all rows, widened a little so the curves do not touch the frame.
std::pair<double, double> range_of(const std::vector<EpochRow>& rows, std::initializer_list<double EpochRow::*> fields) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : rows)
    for (auto f : fields) {
      lo = std::min(lo, r.*f);
      hi = std::max(hi, r.*f);
    }
  const double pad = hi > lo ? 0.05 * (hi - lo) : 0.05;
  return {lo - pad, hi + pad};
}

}  // namespace

std::string write_training_plot(const std::string& directory) {
  namespace fs = std::filesystem;
  const auto rows = read_training_csv(fs::path(directory) / "training.csv");
  cv::Mat image(360, 800, CV_8UC3, cv::Scalar(255, 255, 255));
  const double last = rows.back().epoch;
  const auto [loss_lo, loss_hi] = range_of(rows, {&EpochRow::loss});
  const Panel loss{cv::Rect(70, 40, 300, 260), std::max(0.0, loss_lo), loss_hi, last};
  const auto [acc_lo, acc_hi] = range_of(rows, {&EpochRow::train_accuracy, &EpochRow::test_accuracy});
  const Panel accuracy{cv::Rect(470, 40, 300, 260), std::max(0.0, acc_lo), std::min(1.0, acc_hi), last};
  const cv::Scalar blue(180, 100, 30), orange(30, 120, 230), green(60, 160, 40);  // BGR
  draw_axes(image, loss, "training loss (cross-entropy)", "%.3f");
  draw_series(image, loss, rows, &EpochRow::loss, blue);
  draw_axes(image, accuracy, "top-1 accuracy", "%.3f");
  draw_series(image, accuracy, rows, &EpochRow::train_accuracy, orange);
  draw_series(image, accuracy, rows, &EpochRow::test_accuracy, green);
  cv::putText(image, "train", {accuracy.area.x + accuracy.area.width - 60, accuracy.area.y + accuracy.area.height - 30}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              orange, 1, cv::LINE_AA);
  cv::putText(image, "test", {accuracy.area.x + accuracy.area.width - 60, accuracy.area.y + accuracy.area.height - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              green, 1, cv::LINE_AA);
  const std::string path = (fs::path(directory) / "training.png").string();
  render::write_png_file(path, image);
  return path;
}

}  // namespace mite::scenarios
