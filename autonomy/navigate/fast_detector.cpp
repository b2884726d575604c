#include "autonomy/navigate/fast_detector.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mite::navigate {

sim::Problems FastParams::validate() const {
  sim::Problems problems;
  sim::require_int_in(problems, "threshold", threshold, 0, 255);
  return problems;
}

namespace {

void require_gray8(const cv::Mat& image, const char* who) {
  if (image.empty() || image.type() != CV_8UC1) {
    throw std::invalid_argument(std::string(who) + ": expected a non-empty 8-bit single-channel image");
  }
}

// Bresenham circle of radius 3 in OpenCV's order, so stage indices match cv::FAST.
constexpr std::array<std::array<int, 2>, 16> kCircle = {{{0, 3}, {1, 3}, {2, 2}, {3, 1}, {3, 0},
                                                         {3, -1}, {2, -2}, {1, -3}, {0, -3},
                                                         {-1, -3}, {-2, -2}, {-3, -1}, {-3, 0},
                                                         {-3, 1}, {-2, 2}, {-1, 3}}};
constexpr int kArc = 9;

}  // namespace

DetectorWork count_fast_work(const cv::Mat& image, int threshold, bool nonmax_suppression) {
  require_gray8(image, "count_fast_work");
  threshold = std::clamp(threshold, 0, 255);
  DetectorWork work;
  if (image.rows < 7 || image.cols < 7) return work;

  // The circle, then its first kArc - 1 pixels again, so an arc scan never wraps an index.
  std::array<int, 16 + kArc - 1> offset{};
  for (std::size_t k = 0; k < offset.size(); ++k) {
    offset[k] = kCircle[k % 16][0] + kCircle[k % 16][1] * static_cast<int>(image.step);
  }
  // 1: darker than centre - t, 2: brighter than centre + t (OpenCV's strict inequalities).
  std::array<unsigned char, 511> table{};
  for (int d = -255; d <= 255; ++d) table[d + 255] = d < -threshold ? 1 : (d > threshold ? 2 : 0);

  constexpr std::array<int, 6> stage2 = {2, 10, 4, 12, 6, 14};
  constexpr std::array<int, 8> stage3 = {1, 9, 3, 11, 5, 13, 7, 15};

  std::uint64_t comparisons = 0;
  std::uint64_t candidates = 0;
  // The arc scan of a pixel whose staged tests left the polarities d (1 darker, 2 brighter).
  auto scan_arc = [&](const unsigned char* p, const unsigned char* tab, int d) {
    for (int polarity = 1; polarity <= 2; ++polarity) {
      if ((d & polarity) == 0) continue;
      int run = 0;
      for (std::size_t k = 0; k < offset.size(); ++k) {
        ++comparisons;
        if (tab[p[offset[k]]] & polarity) {
          if (++run >= kArc) return true;
        } else {
          run = 0;
        }
      }
    }
    return false;
  };
  auto count_pixel = [&](const unsigned char* p) {
    const unsigned char* tab = table.data() + 255 - p[0];
    comparisons += 2;
    int d = tab[p[offset[0]]] | tab[p[offset[8]]];
    if (d == 0) return;
    for (std::size_t i = 0; i < stage2.size(); i += 2) d &= tab[p[offset[stage2[i]]]] | tab[p[offset[stage2[i + 1]]]];
    comparisons += 6;
    if (d == 0) return;
    for (std::size_t i = 0; i < stage3.size(); i += 2) d &= tab[p[offset[stage3[i]]]] | tab[p[offset[stage3[i + 1]]]];
    comparisons += 8;
    if (d != 0 && scan_arc(p, tab, d)) ++candidates;
  };

  for (int y = 3; y < image.rows - 3; ++y) {
    const unsigned char* row = image.ptr<unsigned char>(y);
    int x = 3;
#if defined(__SSE2__)
    // Sixteen pixels at a time through the staged tests, as 0xFF/0x00 lane masks; only the few
    // pixels that pass all three go to the arc scan one by one. Same counts as count_pixel.
    const __m128i t = _mm_set1_epi8(static_cast<char>(threshold));
    const __m128i zero = _mm_setzero_si128();
    auto nonzero = [&](__m128i a) { return _mm_xor_si128(_mm_cmpeq_epi8(a, zero), _mm_set1_epi8(-1)); };
    for (; x + 16 <= image.cols - 3; x += 16) {
      const unsigned char* p = row + x;
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      const __m128i lo = _mm_subs_epu8(v, t);  // a pixel darker than this is "darker" (none if 0)
      const __m128i hi = _mm_adds_epu8(v, t);  // brighter than this is "brighter" (none if 255)
      auto pair = [&](int a, int b, __m128i& darker, __m128i& brighter) {
        const __m128i ca = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + offset[a]));
        const __m128i cb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + offset[b]));
        darker = nonzero(_mm_or_si128(_mm_subs_epu8(lo, ca), _mm_subs_epu8(lo, cb)));
        brighter = nonzero(_mm_or_si128(_mm_subs_epu8(ca, hi), _mm_subs_epu8(cb, hi)));
      };
      __m128i darker, brighter, pair_darker, pair_brighter;
      pair(0, 8, darker, brighter);
      comparisons += 2 * 16;
      const unsigned first = static_cast<unsigned>(_mm_movemask_epi8(_mm_or_si128(darker, brighter)));
      if (first == 0) continue;
      for (std::size_t i = 0; i < stage2.size(); i += 2) {
        pair(stage2[i], stage2[i + 1], pair_darker, pair_brighter);
        darker = _mm_and_si128(darker, pair_darker);
        brighter = _mm_and_si128(brighter, pair_brighter);
      }
      comparisons += 6 * static_cast<std::uint64_t>(std::popcount(first));
      const unsigned second = static_cast<unsigned>(_mm_movemask_epi8(_mm_or_si128(darker, brighter)));
      if (second == 0) continue;
      for (std::size_t i = 0; i < stage3.size(); i += 2) {
        pair(stage3[i], stage3[i + 1], pair_darker, pair_brighter);
        darker = _mm_and_si128(darker, pair_darker);
        brighter = _mm_and_si128(brighter, pair_brighter);
      }
      comparisons += 8 * static_cast<std::uint64_t>(std::popcount(second));
      const unsigned third_darker = static_cast<unsigned>(_mm_movemask_epi8(darker));
      const unsigned third_brighter = static_cast<unsigned>(_mm_movemask_epi8(brighter));
      for (unsigned lanes = third_darker | third_brighter; lanes != 0; lanes &= lanes - 1) {
        const int lane = std::countr_zero(lanes);
        const int d = static_cast<int>(((third_darker >> lane) & 1u) | (((third_brighter >> lane) & 1u) << 1));
        if (scan_arc(p + lane, table.data() + 255 - p[lane], d)) ++candidates;
      }
    }
#endif
    for (; x < image.cols - 3; ++x) count_pixel(row + x);
  }
  work.pixels_tested = static_cast<std::uint64_t>(image.rows - 6) * static_cast<std::uint64_t>(image.cols - 6);
  work.comparisons = comparisons;
  work.candidates = candidates;
  work.nms_comparisons = nonmax_suppression ? 8 * candidates : 0;
  return work;
}

KeypointDetection detect_fast(const cv::Mat& image, const FastParams& params) {
  require_gray8(image, "detect_fast");
  KeypointDetection result;
  const int threshold = std::clamp(params.threshold, 0, 255);
  cv::FAST(image, result.keypoints, threshold, params.nonmax_suppression,
           cv::FastFeatureDetector::TYPE_9_16);
  if (params.count_work) result.work = count_fast_work(image, threshold, params.nonmax_suppression);
  return result;
}

}  // namespace mite::navigate
