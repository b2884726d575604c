#include "autonomy/navigate/slipd.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mite::navigate {

std::size_t SlipdMask::nonzero_count() const {
  std::size_t n = 0;
  for (double w : weights) n += (w != 0.0);
  return n;
}

sim::Problems SlipdMask::validate() const {
  sim::Problems problems;
  if (patch_size < 3 || patch_size > 31 || patch_size % 2 == 0) {
    problems.push_back("patch_size: expected an odd integer in [3, 31], got " + std::to_string(patch_size));
  }
  if (!(leak >= 0.0 && leak < 1.0)) problems.push_back("leak: expected a number in [0, 1), got " + sim::format_number(leak));
  const auto expected = static_cast<std::size_t>(patch_size) * static_cast<std::size_t>(patch_size);
  if (patch_size > 0 && weights.size() != expected) {
    problems.push_back("weights: expected " + std::to_string(expected) + " values (patch_size squared), got " +
                       std::to_string(weights.size()));
  }
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i])) {
      problems.push_back("weights/" + std::to_string(i) + ": expected a finite number");
      break;
    }
  }
  return problems;
}

double slipd_score(const SlipdMask& mask, const float* patch) {
  double score = 0.0;
  for (std::size_t j = 0; j < mask.weights.size(); ++j) {
    if (mask.weights[j] != 0.0) score += leaky_relu(mask.weights[j] * patch[j], mask.leak);
  }
  return score;
}

namespace {

void require_usable(const cv::Mat& image, const SlipdMask& mask) {
  if (image.empty() || image.type() != CV_8UC1) {
    throw std::invalid_argument("Leaky-SLIPD: expected a non-empty 8-bit single-channel image");
  }
  const auto problems = mask.validate();
  if (!problems.empty()) throw std::invalid_argument("Leaky-SLIPD mask: " + problems.front());
}

}  // namespace

cv::Mat slipd_score_map(const cv::Mat& image, const SlipdMask& mask, DetectorWork* work) {
  require_usable(image, mask);
  const int n = mask.patch_size;
  const int r = n / 2;
  cv::Mat scores(image.size(), CV_32F, cv::Scalar(-std::numeric_limits<float>::infinity()));
  if (image.rows < n || image.cols < n) return scores;

  // A per-tap table of leaky_relu(w * x(I)) over the 256 intensities: the same arithmetic as
  // slipd_score, evaluated once per intensity instead of once per pixel.
  struct Tap {
    int dy, dx;
    std::array<float, 256> value;
  };
  std::vector<Tap> taps;
  for (int j = 0; j < n * n; ++j) {
    const double w = mask.weights[static_cast<std::size_t>(j)];
    if (w == 0.0) continue;
    Tap tap{j / n - r, j % n - r, {}};
    for (int i = 0; i < 256; ++i) {
      tap.value[static_cast<std::size_t>(i)] =
          static_cast<float>(leaky_relu(w * static_cast<float>(slipd_input(static_cast<unsigned char>(i))), mask.leak));
    }
    taps.push_back(tap);
  }

  const int width = image.cols - 2 * r;
  std::vector<float> acc(static_cast<std::size_t>(width));
  for (int y = r; y < image.rows - r; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (const Tap& tap : taps) {
      const unsigned char* src = image.ptr<unsigned char>(y + tap.dy) + r + tap.dx;
      for (int x = 0; x < width; ++x) acc[static_cast<std::size_t>(x)] += tap.value[src[x]];
    }
    float* out = scores.ptr<float>(y) + r;
    for (int x = 0; x < width; ++x) out[x] = acc[static_cast<std::size_t>(x)];
  }
  if (work != nullptr) {
    const auto scored = static_cast<std::uint64_t>(image.rows - 2 * r) * static_cast<std::uint64_t>(width);
    work->pixels_tested += scored;
    work->macs += scored * taps.size();
    work->comparisons += scored * taps.size();
  }
  return scores;
}

KeypointDetection detect_slipd(const cv::Mat& image, const SlipdMask& mask, double threshold) {
  KeypointDetection result;
  const cv::Mat scores = slipd_score_map(image, mask, &result.work);
  const int r = mask.patch_size / 2;
  // One pixel more than the patch radius, so every maximum has all 8 neighbours scored.
  const int border = r + 1;
  std::uint64_t threshold_tests = 0;
  std::uint64_t candidates = 0;
  const auto thr = static_cast<float>(threshold);
  for (int y = border; y < scores.rows - border; ++y) {
    const float* above = scores.ptr<float>(y - 1);
    const float* row = scores.ptr<float>(y);
    const float* below = scores.ptr<float>(y + 1);
    for (int x = border; x < scores.cols - border; ++x) {
      const float s = row[x];
      ++threshold_tests;
      if (!(s > thr)) continue;
      ++candidates;
      // Strictly above neighbours that come earlier in raster order, at least equal to later
      // ones: exactly one pixel of a flat plateau survives.
      if (!(s > above[x - 1] && s > above[x] && s > above[x + 1] && s > row[x - 1] &&
            s >= row[x + 1] && s >= below[x - 1] && s >= below[x] && s >= below[x + 1])) {
        continue;
      }
      result.keypoints.emplace_back(cv::Point2f(static_cast<float>(x), static_cast<float>(y)),
                                    static_cast<float>(mask.patch_size), -1.0f, s);
    }
  }
  result.work.comparisons += threshold_tests;
  result.work.candidates += candidates;
  result.work.nms_comparisons += 8 * candidates;
  return result;
}

}  // namespace mite::navigate
