// mite's pyramidal LK (autonomy/navigate/pyramidal_lk.hpp): its SIMD and scalar kernels give
// the same bits, it agrees with OpenCV's calcOpticalFlowPyrLK to the rounding of OpenCV's float
// window sums, it recovers a known shift, and it loses what it cannot track.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "autonomy/navigate/pyramidal_lk.hpp"
#include "synthetic_scene.hpp"

namespace mite::navigate {
namespace {

using testing::SyntheticRoom;

struct Frames {
  cv::Mat previous, next;
};

// Two views of the textured room 3 cm and 1 degree apart: real perspective motion, so windows
// warp and a few points fail, as in a run.
Frames room_frames(double noise_sigma = 0.0) {
  static const SyntheticRoom room;
  const PinholeIntrinsics camera = testing::test_camera();
  Frames f;
  f.previous = room.render(testing::pose_from_yaw(0.0, {0.0, 0.0, 0.0}), camera, {128, 128});
  f.next = room.render(testing::pose_from_yaw(0.0175, {0.01, 0.0, 0.03}), camera, {128, 128});
  if (noise_sigma > 0.0) {
    sim::RandomStream stream(3, "lk-test-noise");
    f.previous = testing::add_gaussian_noise(f.previous, noise_sigma, stream);
    f.next = testing::add_gaussian_noise(f.next, noise_sigma, stream);
  }
  return f;
}

// A grid of points over the whole image, borders included, plus a few just outside.
std::vector<cv::Point2f> grid_points() {
  std::vector<cv::Point2f> points;
  for (float y = 0.25f; y < 128.f; y += 6.3f)
    for (float x = 0.5f; x < 128.f; x += 5.9f) points.emplace_back(x, y);
  points.emplace_back(-3.f, 60.f);
  points.emplace_back(130.5f, 10.f);
  points.emplace_back(64.f, 127.9f);
  return points;
}

std::vector<cv::Mat> pyramid_of(const cv::Mat& image, int window, int levels) {
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(image, pyramid, cv::Size(window, window), levels, true);
  return pyramid;
}

LkTracks track(const Frames& f, int window, int levels, LkKernels kernels) {
  LkTrackParams params;
  params.window = window;
  params.kernels = kernels;
  return track_pyramidal_lk(pyramid_of(f.previous, window, levels), pyramid_of(f.next, window, levels), grid_points(),
                            levels, params);
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every point's position, flag and error, bit for bit.
void expect_same_tracks(const LkTracks& a, const LkTracks& b, const std::string& what) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.found[i], b.found[i]) << what << ", point " << i;
    ASSERT_TRUE(same_bits(a.points[i].x, b.points[i].x) && same_bits(a.points[i].y, b.points[i].y)) << what << ", point " << i;
    ASSERT_TRUE(same_bits(a.error[i], b.error[i])) << what << ", point " << i;
  }
}

std::size_t found_count(const LkTracks& t) { return static_cast<std::size_t>(std::count(t.found.begin(), t.found.end(), 1)); }

// The fastest kernels (AVX2 where the CPU has it) and SSE2 against the scalar reference.
TEST(PyramidalLk, SimdAndScalarKernelsGiveTheSameBits) {
  for (double sigma : {0.0, 8.0}) {
    const Frames f = room_frames(sigma);
    // Under 8 (scalar only), multiples of 8, sides whose last chunk overlaps, odd and even
    // chunk counts, and the widest.
    for (int window : {3, 7, 8, 9, 15, 16, 21, 24, 31, 40, 101}) {
      const LkTracks scalar = track(f, window, 2, LkKernels::scalar);
      const std::string what = "window " + std::to_string(window) + ", sigma " + std::to_string(sigma);
      expect_same_tracks(track(f, window, 2, LkKernels::fastest), scalar, what + ", fastest");
      expect_same_tracks(track(f, window, 2, LkKernels::sse2), scalar, what + ", sse2");
      EXPECT_GT(found_count(scalar), scalar.points.size() / 2) << what;  // the comparison covered real tracks
    }
  }
}

// The largest sums a window can produce: 2x2 checks of 0 and 255 give every pixel a Scharr
// derivative of +-4080, and the next image, the checks moved by a pixel, differs by +-255 where
// the derivative has the difference's sign. The SIMD kernels add in 32-bit lanes and must move
// their sums to 64 bits before those overflow, which at the widest window is every two rows.
TEST(PyramidalLk, ExtremeImagesDoNotOverflowTheSimdSums) {
  Frames f;
  f.previous = cv::Mat(128, 128, CV_8UC1);
  f.next = cv::Mat(128, 128, CV_8UC1);
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 128; ++x) {
      f.previous.at<std::uint8_t>(y, x) = ((x / 2 + y / 2) % 2) != 0 ? 255 : 0;
      f.next.at<std::uint8_t>(y, x) = (((x + 1) / 2 + (y + 1) / 2) % 2) != 0 ? 255 : 0;
    }
  }
  for (int window : {31, 40, 64, 101}) {
    const LkTracks scalar = track(f, window, 0, LkKernels::scalar);
    expect_same_tracks(track(f, window, 0, LkKernels::fastest), scalar, "window " + std::to_string(window) + ", fastest");
    expect_same_tracks(track(f, window, 0, LkKernels::sse2), scalar, "window " + std::to_string(window) + ", sse2");
    EXPECT_GT(found_count(scalar), 0u) << "window " << window;
  }
}

TEST(PyramidalLk, AgreesWithOpenCvToTheRoundingOfItsFloatSums) {
  for (double sigma : {0.0, 8.0}) {
    const Frames f = room_frames(sigma);
    for (int window : {8, 15, 16, 21}) {
      const int levels = 2;
      const std::vector<cv::Point2f> points = grid_points();
      const LkTracks ours = track(f, window, levels, LkKernels::fastest);
      std::vector<cv::Point2f> theirs;
      std::vector<unsigned char> status;
      std::vector<float> error;
      cv::setNumThreads(1);
      cv::calcOpticalFlowPyrLK(pyramid_of(f.previous, window, levels), pyramid_of(f.next, window, levels), points, theirs,
                               status, error, cv::Size(window, window), levels,
                               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
      std::size_t both = 0, close = 0, status_differs = 0;
      double worst_error_gap = 0.0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (ours.found[i] != status[i]) ++status_differs;
        if (!ours.found[i] || !status[i]) continue;
        ++both;
        const double gap = std::hypot(ours.points[i].x - theirs[i].x, ours.points[i].y - theirs[i].y);
        if (gap < 1e-3) ++close;
        worst_error_gap = std::max(worst_error_gap, std::abs(static_cast<double>(ours.error[i] - error[i])));
      }
      ASSERT_GT(both, points.size() / 2) << "window " << window;
      // Float sums of some 10^9 round at ~10^-7 relative, which moves a Gauss-Newton step by
      // ~10^-5 px; where that flips a stopping test a track ends one step apart. So nearly
      // every track agrees to a thousandth of a pixel, and none is lost by one and found by
      // the other.
      EXPECT_EQ(status_differs, 0u) << "window " << window << ", sigma " << sigma;
      EXPECT_GE(static_cast<double>(close), 0.97 * static_cast<double>(both))
          << "window " << window << ", sigma " << sigma << ": " << close << " of " << both;
      EXPECT_LT(worst_error_gap, 0.05) << "window " << window << ", sigma " << sigma;
    }
  }
}

TEST(PyramidalLk, RecoversAKnownSubpixelShift) {
  // The room's texture blurred, so that resampling it by a fraction of a pixel is exact enough
  // (its rectangles' sharp edges ring under any interpolation).
  cv::Mat previous;
  cv::GaussianBlur(room_frames().previous, previous, cv::Size(0, 0), 1.5);
  // next(x, y) = previous(x - 1.25, y + 0.75): every point moves by (+1.25, -0.75), a shift
  // warpAffine's 1/32-pixel bilinear tables represent exactly.
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 1.25, 0, 1, -0.75);
  cv::Mat next;
  cv::warpAffine(previous, next, shift, previous.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  std::vector<cv::Point2f> points;
  for (float y = 30.f; y <= 98.f; y += 8.f)
    for (float x = 30.f; x <= 98.f; x += 8.f) points.emplace_back(x, y);
  LkTrackParams params;
  params.window = 15;
  const LkTracks tracks = track_pyramidal_lk(pyramid_of(previous, 15, 2), pyramid_of(next, 15, 2), points, 2, params);
  std::size_t found = 0;
  double total_gap = 0.0;
  cv::Point2d mean_shift;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!tracks.found[i]) continue;
    ++found;
    mean_shift += cv::Point2d(tracks.points[i] - points[i]);
    const double gap = std::hypot(tracks.points[i].x - points[i].x - 1.25, tracks.points[i].y - points[i].y + 0.75);
    EXPECT_LT(gap, 0.1) << "point " << i;
    total_gap += gap;
    EXPECT_LT(tracks.error[i], 2.0f) << "point " << i;  // the same texture, resampled
  }
  ASSERT_GE(found, points.size() - 2);
  EXPECT_LT(total_gap / static_cast<double>(found), 0.03);
  mean_shift /= static_cast<double>(found);
  EXPECT_NEAR(mean_shift.x, 1.25, 0.005);
  EXPECT_NEAR(mean_shift.y, -0.75, 0.005);
}

TEST(PyramidalLk, LosesPointsOutOfReachAndOnFlatPatches) {
  cv::Mat flat(128, 128, CV_8UC1, cv::Scalar(90));
  cv::rectangle(flat, cv::Rect(40, 40, 30, 30), cv::Scalar(200), cv::FILLED);
  const std::vector<cv::Point2f> points = {{100.f, 100.f}, {40.f, 40.f}, {-40.f, 50.f}, {50.f, 200.f}};
  LkTrackParams params;
  params.window = 15;
  const LkTracks tracks = track_pyramidal_lk(pyramid_of(flat, 15, 2), pyramid_of(flat, 15, 2), points, 2, params);
  EXPECT_EQ(tracks.found[0], 0) << "a flat patch has no gradient to follow";
  EXPECT_EQ(tracks.found[1], 1) << "a corner tracks";
  EXPECT_NEAR(tracks.points[1].x, 40.f, 1e-3);
  EXPECT_NEAR(tracks.points[1].y, 40.f, 1e-3);
  EXPECT_EQ(tracks.error[1], 0.0f) << "the same image: no difference";
  EXPECT_EQ(tracks.found[2], 0);
  EXPECT_EQ(tracks.error[2], 0.0f);
  EXPECT_EQ(tracks.found[3], 0);
}

TEST(PyramidalLk, RefusesPyramidsItCannotReadSafely) {
  const Frames f = room_frames();
  LkTrackParams params;
  params.window = 15;
  const std::vector<cv::Point2f> points = {{64.f, 64.f}};
  // Built for a window of 8: its border is too narrow for 15.
  try {
    (void)track_pyramidal_lk(pyramid_of(f.previous, 8, 2), pyramid_of(f.next, 8, 2), points, 2, params);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("border narrower than the window (15 px)"), std::string::npos) << e.what();
  }
  // Without derivatives.
  std::vector<cv::Mat> plain;
  cv::buildOpticalFlowPyramid(f.previous, plain, cv::Size(15, 15), 2, false);
  EXPECT_THROW((void)track_pyramidal_lk(plain, pyramid_of(f.next, 15, 2), points, 2, params), std::invalid_argument);
  params.window = 2;
  EXPECT_THROW((void)track_pyramidal_lk(pyramid_of(f.previous, 15, 2), pyramid_of(f.next, 15, 2), points, 2, params),
               std::invalid_argument);
}

}  // namespace
}  // namespace mite::navigate
