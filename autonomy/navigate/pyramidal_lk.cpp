#include "autonomy/navigate/pyramidal_lk.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define MITE_LK_AVX2 1
#endif

namespace mite::navigate {
namespace {

constexpr int kWeightBits = 14;              // the four bilinear weights sum to 1 << 14
constexpr int kGreyShift = kWeightBits - 5;  // interpolated grey levels keep 5 fractional bits
constexpr float kSumScale = 1.0f / (1 << 20);
constexpr int kChunk = 8;  // pixels per SIMD step: eight 16-bit lanes
constexpr int kMaxWindow = 101;
constexpr int kMaxChunks = kMaxWindow / kChunk + 1;

int descale(int value, int bits) { return (value + (1 << (bits - 1))) >> bits; }

struct Weights {
  int w00, w01, w10, w11;
};

// Round to nearest, ties to even (as cvRound): cvtss2si in the default rounding mode, which is
// what lrintf compiles to, without the call.
int round_to_int(float x) {
#if defined(__SSE2__)
  return _mm_cvtss_si32(_mm_set_ss(x));
#else
  return static_cast<int>(std::lrint(x));
#endif
}

Weights bilinear_weights(float a, float b) {
  constexpr float one = 1 << kWeightBits;
  Weights w{};
  w.w00 = round_to_int((1.f - a) * (1.f - b) * one);
  w.w01 = round_to_int(a * (1.f - b) * one);
  w.w10 = round_to_int((1.f - a) * b * one);
  w.w11 = (1 << kWeightBits) - w.w00 - w.w01 - w.w10;
  return w;
}

// Which window column each lane of a row reads. Sides of 8 or more run in chunks of eight
// columns: the full chunks, then, when the side is not a multiple of 8, a last chunk that ends
// at the row's end and so overlaps the one before it. The repeated lanes are not counted: they
// carry zero derivatives and are masked out of the error. Reading only columns the window
// covers keeps every load inside the pyramid's border, as the scalar code's.
struct WindowLayout {
  int side = 0;
  int lanes = 0;  // per row
  std::vector<int> chunk_start;
  std::vector<int> column;              // per lane
  std::vector<std::int16_t> counted;    // per lane: 1 or 0
  std::vector<std::int16_t> keep_mask;  // per lane: all ones or 0
};

WindowLayout window_layout(int side) {
  WindowLayout layout;
  layout.side = side;
  if (side < kChunk) {
    for (int c = 0; c < side; ++c) layout.column.push_back(c);
  } else {
    for (int start = 0; start + kChunk <= side; start += kChunk) layout.chunk_start.push_back(start);
    if (side % kChunk != 0) layout.chunk_start.push_back(side - kChunk);
    for (int start : layout.chunk_start)
      for (int l = 0; l < kChunk; ++l) layout.column.push_back(start + l);
  }
  layout.lanes = static_cast<int>(layout.column.size());
  const int full_columns = side < kChunk ? side : side / kChunk * kChunk;
  for (int lane = 0; lane < layout.lanes; ++lane) {
    const bool repeated = lane >= full_columns && layout.column[lane] < full_columns;
    layout.counted.push_back(repeated ? 0 : 1);
    layout.keep_mask.push_back(repeated ? 0 : -1);
  }
  return layout;
}

// The previous image's window at one point and level, row after row of layout.lanes values:
// grey levels in 1/32 units and the Scharr derivatives, bilinearly interpolated.
struct Patch {
  std::vector<std::int16_t> grey, dx, dy;
  void resize(const WindowLayout& layout) {
    const auto n = static_cast<std::size_t>(layout.side) * static_cast<std::size_t>(layout.lanes);
    grey.assign(n, 0);
    dx.assign(n, 0);
    dy.assign(n, 0);
  }
};

struct GradientSums {
  std::int64_t xx = 0, xy = 0, yy = 0;
};
struct MismatchSums {
  std::int64_t x = 0, y = 0;
};

const std::uint8_t* grey_row(const cv::Mat& image, int y) {
  return image.data + static_cast<std::ptrdiff_t>(y) * static_cast<std::ptrdiff_t>(image.step[0]);
}
const std::int16_t* derivative_row(const cv::Mat& derivative, int y) {
  return reinterpret_cast<const std::int16_t*>(derivative.data +
                                               static_cast<std::ptrdiff_t>(y) * static_cast<std::ptrdiff_t>(derivative.step[0]));
}

// Window row y0's source rows: grey levels and derivative pairs from column x0, and the rows below.
struct PatchRows {
  const std::uint8_t* top;
  const std::uint8_t* bottom;
  const std::int16_t* dtop;
  const std::int16_t* dbottom;
};

PatchRows patch_rows(const cv::Mat& image, const cv::Mat& derivative, int x0, int y0) {
  return PatchRows{grey_row(image, y0) + x0, grey_row(image, y0 + 1) + x0, derivative_row(derivative, y0) + 2 * x0,
                   derivative_row(derivative, y0 + 1) + 2 * x0};
}

int interpolate_grey(const std::uint8_t* top, const std::uint8_t* bottom, int c, const Weights& w) {
  return descale(top[c] * w.w00 + top[c + 1] * w.w01 + bottom[c] * w.w10 + bottom[c + 1] * w.w11, kGreyShift);
}

// ---- scalar kernels: the reference, and the path for sides under 8 ----

GradientSums extract_patch_scalar(const cv::Mat& image, const cv::Mat& derivative, int x0, int y0, const Weights& w,
                                  const WindowLayout& layout, Patch& patch) {
  GradientSums sums;
  for (int y = 0; y < layout.side; ++y) {
    const PatchRows rows = patch_rows(image, derivative, x0, y0 + y);
    for (int lane = 0; lane < layout.lanes; ++lane) {
      const int c = layout.column[lane];
      const int grey = interpolate_grey(rows.top, rows.bottom, c, w);
      int gx = descale(rows.dtop[2 * c] * w.w00 + rows.dtop[2 * c + 2] * w.w01 + rows.dbottom[2 * c] * w.w10 + rows.dbottom[2 * c + 2] * w.w11,
                       kWeightBits);
      int gy = descale(rows.dtop[2 * c + 1] * w.w00 + rows.dtop[2 * c + 3] * w.w01 + rows.dbottom[2 * c + 1] * w.w10 +
                           rows.dbottom[2 * c + 3] * w.w11,
                       kWeightBits);
      if (layout.counted[lane] == 0) gx = gy = 0;
      const std::size_t at = static_cast<std::size_t>(y) * static_cast<std::size_t>(layout.lanes) + static_cast<std::size_t>(lane);
      patch.grey[at] = static_cast<std::int16_t>(grey);
      patch.dx[at] = static_cast<std::int16_t>(gx);
      patch.dy[at] = static_cast<std::int16_t>(gy);
      sums.xx += gx * gx;
      sums.xy += gx * gy;
      sums.yy += gy * gy;
    }
  }
  return sums;
}

// Sums of (J - I) * dI over the window, J interpolated at (x0, y0) + the weights' fraction;
// with `absolute`, the sum of |J - I| over the counted lanes instead (in `x`).
MismatchSums mismatch_scalar(const cv::Mat& next, int x0, int y0, const Weights& w, const WindowLayout& layout,
                             const Patch& patch, bool absolute) {
  MismatchSums sums;
  for (int y = 0; y < layout.side; ++y) {
    const std::uint8_t* top = grey_row(next, y0 + y) + x0;
    const std::uint8_t* bottom = grey_row(next, y0 + y + 1) + x0;
    for (int lane = 0; lane < layout.lanes; ++lane) {
      const std::size_t at = static_cast<std::size_t>(y) * static_cast<std::size_t>(layout.lanes) + static_cast<std::size_t>(lane);
      const int diff = interpolate_grey(top, bottom, layout.column[lane], w) - patch.grey[at];
      if (absolute) {
        sums.x += layout.counted[lane] * std::abs(diff);
      } else {
        sums.x += diff * patch.dx[at];
        sums.y += diff * patch.dy[at];
      }
    }
  }
  return sums;
}

// Calls f(std::integral_constant<int, N>()) with N = `chunks` for the common counts 1-4, so
// that the kernels keep their per-chunk state in registers, and N = 0 (any count) otherwise.
template <typename F>
MismatchSums by_chunk_count(int chunks, F&& f) {
  switch (chunks) {
    case 1: return f(std::integral_constant<int, 1>());
    case 2: return f(std::integral_constant<int, 2>());
    case 3: return f(std::integral_constant<int, 3>());
    case 4: return f(std::integral_constant<int, 4>());
    default: return f(std::integral_constant<int, 0>());
  }
}

// ---- SSE2 kernels: the same integers, eight lanes at a time ----
#if defined(__SSE2__)

std::int64_t lane_sum(__m128i v) {
  alignas(16) std::int32_t lanes[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), v);
  return static_cast<std::int64_t>(lanes[0]) + lanes[1] + lanes[2] + lanes[3];
}

// (w0, w1) repeated: _mm_madd_epi16 of it with interleaved (left, right) pixels gives
// left * w0 + right * w1 per pixel, in 32 bits.
__m128i weight_pairs(int w0, int w1) {
  return _mm_set_epi16(static_cast<short>(w1), static_cast<short>(w0), static_cast<short>(w1), static_cast<short>(w0),
                       static_cast<short>(w1), static_cast<short>(w0), static_cast<short>(w1), static_cast<short>(w0));
}

// Eight interpolated grey levels starting at column c (1/32 units, 16 bits).
__m128i interpolate_grey8(const std::uint8_t* top, const std::uint8_t* bottom, __m128i w_top, __m128i w_bottom) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i t0 = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(top)), zero);
  const __m128i t1 = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(top + 1)), zero);
  const __m128i b0 = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(bottom)), zero);
  const __m128i b1 = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(bottom + 1)), zero);
  const __m128i round = _mm_set1_epi32(1 << (kGreyShift - 1));
  __m128i lo = _mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(t0, t1), w_top),
                             _mm_madd_epi16(_mm_unpacklo_epi16(b0, b1), w_bottom));
  __m128i hi = _mm_add_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(t0, t1), w_top),
                             _mm_madd_epi16(_mm_unpackhi_epi16(b0, b1), w_bottom));
  lo = _mm_srai_epi32(_mm_add_epi32(lo, round), kGreyShift);
  hi = _mm_srai_epi32(_mm_add_epi32(hi, round), kGreyShift);
  return _mm_packs_epi32(lo, hi);
}

// Two interpolated derivative pixels, [dx0, dy0, dx1, dy1] in 32 bits, from the interleaved
// (dx, dy) pairs of pixels p, p+1 (top, bottom rows) and their right neighbours.
__m128i interpolate_derivative2(__m128i top, __m128i top_right, __m128i bottom, __m128i bottom_right, bool high,
                                __m128i w_top, __m128i w_bottom) {
  const __m128i t = high ? _mm_unpackhi_epi16(top, top_right) : _mm_unpacklo_epi16(top, top_right);
  const __m128i b = high ? _mm_unpackhi_epi16(bottom, bottom_right) : _mm_unpacklo_epi16(bottom, bottom_right);
  const __m128i sum = _mm_add_epi32(_mm_madd_epi16(t, w_top), _mm_madd_epi16(b, w_bottom));
  const __m128i d = _mm_srai_epi32(_mm_add_epi32(sum, _mm_set1_epi32(1 << (kWeightBits - 1))), kWeightBits);
  return _mm_shuffle_epi32(d, _MM_SHUFFLE(3, 1, 2, 0));  // [dx0, dx1, dy0, dy1]
}

__m128i load16(const std::int16_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }

GradientSums extract_patch_sse2(const cv::Mat& image, const cv::Mat& derivative, int x0, int y0, const Weights& w,
                                const WindowLayout& layout, Patch& patch) {
  const __m128i w_top = weight_pairs(w.w00, w.w01);
  const __m128i w_bottom = weight_pairs(w.w10, w.w11);
  // A madd adds at most 2 * 4081^2 < 2^31 / 64 to a lane, so 64 chunk-rows fit in 32 bits
  // before the lanes are added into 64-bit sums.
  const int chunks = static_cast<int>(layout.chunk_start.size());
  const int rows_per_flush = std::max(1, 64 / chunks);
  GradientSums sums;
  __m128i sxx = _mm_setzero_si128(), sxy = _mm_setzero_si128(), syy = _mm_setzero_si128();
  for (int y = 0; y < layout.side; ++y) {
    const PatchRows rows = patch_rows(image, derivative, x0, y0 + y);
    const std::size_t row_at = static_cast<std::size_t>(y) * static_cast<std::size_t>(layout.lanes);
    for (std::size_t k = 0; k < layout.chunk_start.size(); ++k) {
      const int c = layout.chunk_start[k];
      const std::size_t at = row_at + k * kChunk;
      const __m128i grey = interpolate_grey8(rows.top + c, rows.bottom + c, w_top, w_bottom);
      const std::int16_t* pt = rows.dtop + 2 * c;
      const std::int16_t* pb = rows.dbottom + 2 * c;
      const __m128i t0 = load16(pt), t1 = load16(pt + 8), tr0 = load16(pt + 2), tr1 = load16(pt + 10);
      const __m128i b0 = load16(pb), b1 = load16(pb + 8), br0 = load16(pb + 2), br1 = load16(pb + 10);
      const __m128i d01 = interpolate_derivative2(t0, tr0, b0, br0, false, w_top, w_bottom);
      const __m128i d23 = interpolate_derivative2(t0, tr0, b0, br0, true, w_top, w_bottom);
      const __m128i d45 = interpolate_derivative2(t1, tr1, b1, br1, false, w_top, w_bottom);
      const __m128i d67 = interpolate_derivative2(t1, tr1, b1, br1, true, w_top, w_bottom);
      const __m128i keep = load16(layout.keep_mask.data() + k * kChunk);
      const __m128i gx = _mm_and_si128(
          _mm_packs_epi32(_mm_unpacklo_epi64(d01, d23), _mm_unpacklo_epi64(d45, d67)), keep);
      const __m128i gy = _mm_and_si128(
          _mm_packs_epi32(_mm_unpackhi_epi64(d01, d23), _mm_unpackhi_epi64(d45, d67)), keep);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(patch.grey.data() + at), grey);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(patch.dx.data() + at), gx);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(patch.dy.data() + at), gy);
      sxx = _mm_add_epi32(sxx, _mm_madd_epi16(gx, gx));
      sxy = _mm_add_epi32(sxy, _mm_madd_epi16(gx, gy));
      syy = _mm_add_epi32(syy, _mm_madd_epi16(gy, gy));
    }
    if ((y + 1) % rows_per_flush == 0 || y + 1 == layout.side) {
      sums.xx += lane_sum(sxx);
      sums.xy += lane_sum(sxy);
      sums.yy += lane_sum(syy);
      sxx = sxy = syy = _mm_setzero_si128();
    }
  }
  return sums;
}

// The patch's rows, walked one window row at a time.
struct PatchCursor {
  const std::int16_t* grey;
  const std::int16_t* dx;
  const std::int16_t* dy;
  int lanes;
  PatchCursor(const Patch& patch, const WindowLayout& layout)
      : grey(patch.grey.data()), dx(patch.dx.data()), dy(patch.dy.data()), lanes(layout.lanes) {}
  void next_row() {
    grey += lanes;
    dx += lanes;
    dy += lanes;
  }
};

// Row `row`'s pixels c..c+7, each paired with its right neighbour: pixels 0-3 in `lo`, 4-7 in `hi`.
inline void load_pixel_pairs(const std::uint8_t* row, int c, __m128i& lo, __m128i& hi) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i p = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c)), zero);
  const __m128i q = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c + 1)), zero);
  lo = _mm_unpacklo_epi16(p, q);
  hi = _mm_unpackhi_epi16(p, q);
}

// One chunk of one window row: J interpolated between the chunk's top-row pairs and row `below`
// (whose pairs become the next row's top), then (J - I) * dI, or |J - I| on counted lanes,
// added to the 32-bit lanes of sx, sy. `at` is the chunk's first lane in the patch row.
template <bool kAbsolute>
inline void mismatch_chunk_sse2(__m128i& top_lo, __m128i& top_hi, const std::uint8_t* below, int c, __m128i w_top,
                                __m128i w_bottom, const std::int16_t* grey, const std::int16_t* dx, const std::int16_t* dy,
                                const std::int16_t* counted, __m128i& sx, __m128i& sy) {
  const __m128i round = _mm_set1_epi32(1 << (kGreyShift - 1));
  __m128i below_lo, below_hi;
  load_pixel_pairs(below, c, below_lo, below_hi);
  __m128i lo = _mm_add_epi32(_mm_madd_epi16(top_lo, w_top), _mm_madd_epi16(below_lo, w_bottom));
  __m128i hi = _mm_add_epi32(_mm_madd_epi16(top_hi, w_top), _mm_madd_epi16(below_hi, w_bottom));
  top_lo = below_lo;
  top_hi = below_hi;
  lo = _mm_srai_epi32(_mm_add_epi32(lo, round), kGreyShift);
  hi = _mm_srai_epi32(_mm_add_epi32(hi, round), kGreyShift);
  const __m128i diff = _mm_sub_epi16(_mm_packs_epi32(lo, hi), load16(grey));
  if constexpr (kAbsolute) {
    const __m128i magnitude = _mm_max_epi16(diff, _mm_sub_epi16(_mm_setzero_si128(), diff));
    sx = _mm_add_epi32(sx, _mm_madd_epi16(magnitude, load16(counted)));
  } else {
    sx = _mm_add_epi32(sx, _mm_madd_epi16(diff, load16(dx)));
    sy = _mm_add_epi32(sy, _mm_madd_epi16(diff, load16(dy)));
  }
}

// Eight lanes at a time, each window row's grey levels interpolated from the row and the one
// below it. A row of the next image is loaded and widened once and serves twice: as the bottom
// of one window row and the top of the next.
template <bool kAbsolute, int kChunks>
MismatchSums mismatch_sse2_chunks(const cv::Mat& next, int x0, int y0, const Weights& w, const WindowLayout& layout,
                                  const Patch& patch, int chunks) {
  const int n = kChunks > 0 ? kChunks : chunks;
  const __m128i w_top = weight_pairs(w.w00, w.w01);
  const __m128i w_bottom = weight_pairs(w.w10, w.w11);
  const __m128i zero = _mm_setzero_si128();
  // A madd adds at most 2 * 8161 * 4081 < 2^31 / 31 to a lane, so 31 chunk-rows fit in 32
  // bits before the lanes are added into 64-bit sums.
  const int rows_per_flush = std::max(1, 31 / n);
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(next.step[0]);
  const int* starts = layout.chunk_start.data();
  const std::int16_t* counted = layout.counted.data();
  PatchCursor at_row(patch, layout);
  // Per chunk: the current top row's pixels c..c+7 paired with their right neighbours.
  constexpr int kMax = kChunks > 0 ? kChunks : kMaxChunks;
  __m128i pairs_lo[kMax], pairs_hi[kMax];
  const std::uint8_t* row = grey_row(next, y0) + x0;
  for (int k = 0; k < n; ++k) load_pixel_pairs(row, starts[k], pairs_lo[k], pairs_hi[k]);

  MismatchSums sums;
  __m128i sx = zero, sy = zero;
  for (int y = 0; y < layout.side; ++y) {
    row += step;
    for (int k = 0; k < n; ++k) {
      const int at = k * kChunk;
      mismatch_chunk_sse2<kAbsolute>(pairs_lo[k], pairs_hi[k], row, starts[k], w_top, w_bottom, at_row.grey + at, at_row.dx + at, at_row.dy + at,
                                     counted + at, sx, sy);
    }
    at_row.next_row();
    if ((y + 1) % rows_per_flush == 0 || y + 1 == layout.side) {
      sums.x += lane_sum(sx);
      if constexpr (!kAbsolute) sums.y += lane_sum(sy);
      sx = sy = zero;
    }
  }
  return sums;
}

#endif

// ---- AVX2 kernel: two chunks side by side in one 256-bit register ----
#if defined(MITE_LK_AVX2)

__attribute__((target("avx2"))) std::int64_t lane_sum256(const __m256i& v) {
  alignas(32) std::int32_t lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), v);
  std::int64_t sum = 0;
  for (std::int32_t lane : lanes) sum += lane;
  return sum;
}

// Chunks at columns c0 and c1 of a row, each pixel paired with its right neighbour, as in
// interpolate_grey8: pixels 0-3 of each chunk in `lo`, 4-7 in `hi`.
__attribute__((target("avx2"), always_inline)) inline void load_chunk_pair(const std::uint8_t* row, int c0, int c1,
                                                                         __m256i& lo, __m256i& hi) {
  const __m256i a = _mm256_cvtepu8_epi16(_mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c0)),
                                                           _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c1))));
  const __m256i b = _mm256_cvtepu8_epi16(_mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c0 + 1)),
                                                           _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c1 + 1))));
  lo = _mm256_unpacklo_epi16(a, b);
  hi = _mm256_unpackhi_epi16(a, b);
}

int packed_pair(int w0, int w1) {
  return static_cast<int>((static_cast<std::uint32_t>(w1) << 16) | (static_cast<std::uint32_t>(w0) & 0xFFFFu));
}

// mismatch_sse2_chunks with chunks 2p and 2p + 1 in the low and high halves of one register
// (_mm256_unpack*, madd and packs work within each half, so each half is one chunk's SSE2
// arithmetic); an odd last chunk runs in 128 bits. The same integers, so the same sums.
template <bool kAbsolute, int kChunks>
__attribute__((target("avx2"))) MismatchSums mismatch_avx2_chunks(const cv::Mat& next, int x0, int y0, const Weights& w,
                                                                  const WindowLayout& layout, const Patch& patch,
                                                                  int chunks) {
  const int n = kChunks > 0 ? kChunks : chunks;
  const int pairs = n / 2;
  const bool odd = n % 2 != 0;
  const __m256i w_top = _mm256_set1_epi32(packed_pair(w.w00, w.w01));
  const __m256i w_bottom = _mm256_set1_epi32(packed_pair(w.w10, w.w11));
  const __m256i round = _mm256_set1_epi32(1 << (kGreyShift - 1));
  const __m128i w_top1 = _mm256_castsi256_si128(w_top), w_bottom1 = _mm256_castsi256_si128(w_bottom);
  const __m128i zero1 = _mm_setzero_si128();
  // Each lane takes one madd per row and pair (at most 2 * 8161 * 4081 < 2^31 / 31).
  const int rows_per_flush = std::max(1, 31 / std::max(pairs, 1));
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(next.step[0]);
  const int* starts = layout.chunk_start.data();
  const std::int16_t* counted = layout.counted.data();
  PatchCursor at_row(patch, layout);

  constexpr int kMaxPairs = kChunks > 0 ? (kChunks / 2 > 0 ? kChunks / 2 : 1) : kMaxChunks / 2;
  __m256i pairs_lo[kMaxPairs], pairs_hi[kMaxPairs];
  __m128i last_lo = zero1, last_hi = zero1;
  const std::uint8_t* row = grey_row(next, y0) + x0;
  for (int p = 0; p < pairs; ++p) load_chunk_pair(row, starts[2 * p], starts[2 * p + 1], pairs_lo[p], pairs_hi[p]);
  if (odd) load_pixel_pairs(row, starts[n - 1], last_lo, last_hi);

  MismatchSums sums;
  __m256i sx = _mm256_setzero_si256(), sy = _mm256_setzero_si256();
  __m128i sx1 = zero1, sy1 = zero1;
  for (int y = 0; y < layout.side; ++y) {
    row += step;
    for (int p = 0; p < pairs; ++p) {
      __m256i below_lo, below_hi;
      load_chunk_pair(row, starts[2 * p], starts[2 * p + 1], below_lo, below_hi);
      __m256i lo = _mm256_add_epi32(_mm256_madd_epi16(pairs_lo[p], w_top), _mm256_madd_epi16(below_lo, w_bottom));
      __m256i hi = _mm256_add_epi32(_mm256_madd_epi16(pairs_hi[p], w_top), _mm256_madd_epi16(below_hi, w_bottom));
      pairs_lo[p] = below_lo;
      pairs_hi[p] = below_hi;
      lo = _mm256_srai_epi32(_mm256_add_epi32(lo, round), kGreyShift);
      hi = _mm256_srai_epi32(_mm256_add_epi32(hi, round), kGreyShift);
      const int at = 2 * p * kChunk;
      const __m256i diff = _mm256_sub_epi16(_mm256_packs_epi32(lo, hi),
                                            _mm256_loadu_si256(reinterpret_cast<const __m256i*>(at_row.grey + at)));
      if constexpr (kAbsolute) {
        sx = _mm256_add_epi32(sx, _mm256_madd_epi16(_mm256_abs_epi16(diff),
                                                    _mm256_loadu_si256(reinterpret_cast<const __m256i*>(counted + at))));
      } else {
        sx = _mm256_add_epi32(sx, _mm256_madd_epi16(diff, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(at_row.dx + at))));
        sy = _mm256_add_epi32(sy, _mm256_madd_epi16(diff, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(at_row.dy + at))));
      }
    }
    if (odd) {
      const int at = (n - 1) * kChunk;
      mismatch_chunk_sse2<kAbsolute>(last_lo, last_hi, row, starts[n - 1], w_top1, w_bottom1, at_row.grey + at, at_row.dx + at, at_row.dy + at,
                                     counted + at, sx1, sy1);
    }
    at_row.next_row();
    if ((y + 1) % rows_per_flush == 0 || y + 1 == layout.side) {
      sums.x += lane_sum256(sx) + lane_sum(sx1);
      if constexpr (!kAbsolute) sums.y += lane_sum256(sy) + lane_sum(sy1);
      sx = sy = _mm256_setzero_si256();
      sx1 = sy1 = zero1;
    }
  }
  return sums;
}

#endif

// The kernels a call runs: every one gives the same sums, so this only decides the speed.
enum class Kernels { scalar, sse2, avx2 };

Kernels kernels_for(const LkTrackParams& params, const WindowLayout& layout) {
  if (params.kernels == LkKernels::scalar || layout.chunk_start.empty()) return Kernels::scalar;
#if defined(MITE_LK_AVX2)
  if (params.kernels == LkKernels::fastest && __builtin_cpu_supports("avx2")) return Kernels::avx2;
#endif
#if defined(__SSE2__)
  return Kernels::sse2;
#else
  return Kernels::scalar;
#endif
}

GradientSums extract_patch(const cv::Mat& image, const cv::Mat& derivative, int x0, int y0, const Weights& w,
                           const WindowLayout& layout, Patch& patch, Kernels kernels) {
#if defined(__SSE2__)
  if (kernels != Kernels::scalar) return extract_patch_sse2(image, derivative, x0, y0, w, layout, patch);
#endif
  (void)kernels;
  return extract_patch_scalar(image, derivative, x0, y0, w, layout, patch);
}

MismatchSums mismatch(const cv::Mat& next, int x0, int y0, const Weights& w, const WindowLayout& layout,
                      const Patch& patch, bool absolute, Kernels kernels) {
  if (kernels == Kernels::scalar) return mismatch_scalar(next, x0, y0, w, layout, patch, absolute);
  const int chunks = static_cast<int>(layout.chunk_start.size());
  return by_chunk_count(chunks, [&](auto n) {
    constexpr int kChunks = decltype(n)::value;
#if defined(MITE_LK_AVX2)
    if (kernels == Kernels::avx2) {
      return absolute ? mismatch_avx2_chunks<true, kChunks>(next, x0, y0, w, layout, patch, chunks)
                      : mismatch_avx2_chunks<false, kChunks>(next, x0, y0, w, layout, patch, chunks);
    }
#endif
#if defined(__SSE2__)
    return absolute ? mismatch_sse2_chunks<true, kChunks>(next, x0, y0, w, layout, patch, chunks)
                    : mismatch_sse2_chunks<false, kChunks>(next, x0, y0, w, layout, patch, chunks);
#else
    return mismatch_scalar(next, x0, y0, w, layout, patch, absolute);
#endif
  });
}

void require_border(const cv::Mat& level, int window, const char* what, int index) {
  cv::Size whole;
  cv::Point offset;
  level.locateROI(whole, offset);
  if (offset.x < window || offset.y < window || offset.x + level.cols + window > whole.width ||
      offset.y + level.rows + window > whole.height) {
    throw std::invalid_argument(std::string("track_pyramidal_lk: ") + what + " pyramid level " + std::to_string(index) +
                                " has a border narrower than the window (" + std::to_string(window) +
                                " px); build it with cv::buildOpticalFlowPyramid and at least this window");
  }
}

int usable_levels(const std::vector<cv::Mat>& pyramid, const char* what) {
  if (pyramid.size() < 2 || pyramid.size() % 2 != 0) {
    throw std::invalid_argument(std::string("track_pyramidal_lk: the ") + what +
                                " pyramid must hold an image and its derivatives per level");
  }
  for (std::size_t i = 0; i < pyramid.size(); i += 2) {
    if (pyramid[i].type() != CV_8UC1 || pyramid[i + 1].type() != CV_16SC2 || pyramid[i].size() != pyramid[i + 1].size()) {
      throw std::invalid_argument(std::string("track_pyramidal_lk: the ") + what + " pyramid's level " +
                                  std::to_string(i / 2) + " is not an 8-bit image with 16-bit derivative pairs");
    }
  }
  return static_cast<int>(pyramid.size() / 2) - 1;
}

}  // namespace

LkTracks track_pyramidal_lk(const std::vector<cv::Mat>& previous_pyramid, const std::vector<cv::Mat>& next_pyramid,
                            const std::vector<cv::Point2f>& points, int max_level, const LkTrackParams& params) {
  const int side = params.window;
  if (side < 3 || side > kMaxWindow) {
    throw std::invalid_argument("track_pyramidal_lk: the window must be 3 to " + std::to_string(kMaxWindow) + " pixels, got " +
                                std::to_string(side));
  }
  if (max_level < 0) throw std::invalid_argument("track_pyramidal_lk: max_level must be >= 0");
  const int levels =
      std::min({max_level, usable_levels(previous_pyramid, "previous"), usable_levels(next_pyramid, "next")});
  for (int level = 0; level <= levels; ++level) {
    const cv::Mat& previous = previous_pyramid[static_cast<std::size_t>(2 * level)];
    const cv::Mat& next = next_pyramid[static_cast<std::size_t>(2 * level)];
    if (previous.size() != next.size()) {
      throw std::invalid_argument("track_pyramidal_lk: the pyramids' level " + std::to_string(level) + " differ in size");
    }
    require_border(previous, side, "the previous", level);
    require_border(previous_pyramid[static_cast<std::size_t>(2 * level + 1)], side, "the previous derivative", level);
    require_border(next, side, "the next", level);
  }

  const int iterations = std::clamp(params.max_iterations, 0, 100);
  const double epsilon = std::clamp(params.epsilon, 0.0, 10.0);
  const double epsilon_squared = epsilon * epsilon;
  const cv::Point2f half_window((side - 1) * 0.5f, (side - 1) * 0.5f);
  const WindowLayout layout = window_layout(side);
  const Kernels kernels = kernels_for(params, layout);
  Patch patch;
  patch.resize(layout);

  LkTracks tracks;
  tracks.points.assign(points.size(), cv::Point2f());
  tracks.found.assign(points.size(), 1);
  tracks.error.assign(points.size(), 0.0f);

  for (int level = levels; level >= 0; --level) {
    const cv::Mat& image = previous_pyramid[static_cast<std::size_t>(2 * level)];
    const cv::Mat& derivative = previous_pyramid[static_cast<std::size_t>(2 * level + 1)];
    const cv::Mat& next = next_pyramid[static_cast<std::size_t>(2 * level)];
    const float level_scale = static_cast<float>(1.0 / (1 << level));
    // A point leaves the window's reach when the window's corner is a window or more outside
    // the image: the pyramid's border covers the rest.
    auto outside = [&](int x, int y) { return x < -side || x >= image.cols || y < -side || y >= image.rows; };
    for (std::size_t i = 0; i < points.size(); ++i) {
      const cv::Point2f previous_point = points[i] * level_scale;
      cv::Point2f& result = tracks.points[i];
      result = level == levels ? previous_point : result * 2.f;
      const bool finest = level == 0;

      const cv::Point2f corner = previous_point - half_window;
      const int x0 = cvFloor(corner.x), y0 = cvFloor(corner.y);
      if (outside(x0, y0)) {
        if (finest) {
          tracks.found[i] = 0;
          tracks.error[i] = 0.0f;
        }
        continue;
      }
      const GradientSums g =
          extract_patch(image, derivative, x0, y0, bilinear_weights(corner.x - static_cast<float>(x0), corner.y - static_cast<float>(y0)),
                        layout, patch, kernels);
      const float a11 = static_cast<float>(g.xx) * kSumScale;
      const float a12 = static_cast<float>(g.xy) * kSumScale;
      const float a22 = static_cast<float>(g.yy) * kSumScale;
      float determinant = a11 * a22 - a12 * a12;
      const float min_eigenvalue = (a22 + a11 - std::sqrt((a11 - a22) * (a11 - a22) + 4.f * a12 * a12)) /
                                   static_cast<float>(2 * side * side);
      if (min_eigenvalue < params.min_eigenvalue || determinant < FLT_EPSILON) {
        if (finest) tracks.found[i] = 0;
        continue;
      }
      determinant = 1.f / determinant;

      cv::Point2f position = result - half_window;
      cv::Point2f previous_delta;
      for (int j = 0; j < iterations; ++j) {
        const int jx = cvFloor(position.x), jy = cvFloor(position.y);
        if (outside(jx, jy)) {
          if (finest) tracks.found[i] = 0;
          break;
        }
        const MismatchSums m = mismatch(next, jx, jy,
                                        bilinear_weights(position.x - static_cast<float>(jx), position.y - static_cast<float>(jy)),
                                        layout, patch, false, kernels);
        const float b1 = static_cast<float>(m.x) * kSumScale;
        const float b2 = static_cast<float>(m.y) * kSumScale;
        const cv::Point2f delta((a12 * b2 - a22 * b1) * determinant, (a12 * b1 - a11 * b2) * determinant);
        position += delta;
        result = position + half_window;
        if (delta.ddot(delta) <= epsilon_squared) break;
        // Stepping back and forth across the minimum: settle half-way.
        if (j > 0 && std::abs(delta.x + previous_delta.x) < 0.01 && std::abs(delta.y + previous_delta.y) < 0.01) {
          result -= delta * 0.5f;
          break;
        }
        previous_delta = delta;
      }

      if (finest && tracks.found[i]) {
        const cv::Point2f end = result - half_window;
        const int ex = cvFloor(end.x), ey = cvFloor(end.y);
        if (outside(ex, ey)) {
          tracks.found[i] = 0;
          continue;
        }
        const MismatchSums e = mismatch(next, ex, ey, bilinear_weights(end.x - static_cast<float>(ex), end.y - static_cast<float>(ey)),
                                        layout, patch, true, kernels);
        tracks.error[i] = static_cast<float>(e.x) / static_cast<float>(32 * side * side);
      }
    }
  }
  return tracks;
}

}  // namespace mite::navigate
