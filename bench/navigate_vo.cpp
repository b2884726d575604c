// One monocular VO step at 128 x 128 (goal: <= 1 ms on one core). OpenCV is held to one thread.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include <cstdint>
#include <map>
#include <string>

#include "autonomy/navigate/slipd_training.hpp"
#include "autonomy/navigate/visual_odometry.hpp"
#include "tests/navigate/synthetic_scene.hpp"

namespace mite::navigate {
namespace {

struct VoFixture {
  std::vector<cv::Mat> frames;
  Trajectory truth;
  std::vector<double> scales;
  VoParams params;
};

const VoFixture& fixture(DetectorKind kind, double noise_sigma) {
  static std::map<std::pair<int, int>, VoFixture> cache;
  auto& f = cache[{static_cast<int>(kind), static_cast<int>(noise_sigma)}];
  if (!f.frames.empty()) return f;
  const cv::Size size(128, 128);
  const testing::SyntheticRoom room;
  f.truth = testing::forward_trajectory(40, 0.06, 0.01);
  f.scales = ground_truth_scales(f.truth);
  sim::RandomStream noise(1, "bench/vo/noise");
  for (const Pose& pose : f.truth) {
    cv::Mat frame = room.render(pose, testing::test_camera(size), size);
    if (noise_sigma > 0) frame = testing::add_gaussian_noise(frame, noise_sigma, noise);
    f.frames.push_back(frame);
  }
  f.params.camera = testing::test_camera(size);
  f.params.detector.kind = kind;
  // Library defaults otherwise: the paper's Dynamic Thresholding range scaled to 128 x 128
  // (35-70 keypoints), re-detection below 70 tracked points, the detector's LK window (16 x 16
  // for FAST, 24 x 24 for SLIPD), 3 levels.
  f.params.detector.slipd_mask = random_sparse_mask(7, 8, 0.01, 1);
  return f;
}

// The LK settings of scenarios/examples/explore_scripted.json: a 15 x 15 window on 2 levels, dropping
// tracks whose patch error is above 24.
VoParams with_explore_tracking(VoParams params) {
  params.klt.window = 15;
  params.klt.pyramid_levels = 2;
  params.klt.max_error = 24.0;
  return params;
}

// OpenCV's LK with its default window, which the navigation experiments of docs/RESULTS.md pin.
VoParams with_opencv_window(VoParams params) {
  params.klt.tracker = KltTracker::opencv;
  params.klt.window = 21;
  return params;
}

VoParams tracking_variant(const VoParams& params, std::int64_t variant) {
  if (variant == 1) return with_explore_tracking(params);
  if (variant == 2) return with_opencv_window(params);
  return params;
}

std::string tracking_label(std::int64_t variant) {
  if (variant == 1) return ", LK 15x15/2, max_error 24 (explore)";
  if (variant == 2) return ", OpenCV's LK 21x21/3 (the experiments' pin)";
  return ", LK by detector (library default)";
}

// Mean cost per frame over a 40-frame sequence (detections included where they happen).
// Args: detector kind, noise sigma, and the LK settings: 0 the library's defaults, 1 explore's,
// 2 OpenCV's default window.
void BM_VoSequence128(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto kind = static_cast<DetectorKind>(state.range(0));
  const VoFixture& f = fixture(kind, static_cast<double>(state.range(1)));
  const VoParams params = tracking_variant(f.params, state.range(2));
  VoStepWork work;
  for (auto _ : state) {
    VoState vo = initial_vo_state(params);
    for (std::size_t i = 0; i < f.frames.size(); ++i) {
      const VoStepResult step = vo_step(vo, f.frames[i], f.scales[i], params);
      benchmark::DoNotOptimize(step.pose);
      work += step.work;
    }
  }
  const double frames = static_cast<double>(state.iterations()) * static_cast<double>(f.frames.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  state.counters["us_per_frame"] = benchmark::Counter(frames * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["detector_cmp_per_frame"] = static_cast<double>(work.detector.comparisons) / frames;
  state.counters["detector_mac_per_frame"] = static_cast<double>(work.detector.macs) / frames;
  state.counters["klt_points_per_frame"] = static_cast<double>(work.tracker.points) / frames;
  state.counters["ransac_hyp_per_frame"] = static_cast<double>(work.ransac.hypotheses) / frames;
  state.SetLabel(std::string(to_string(kind)) + " sigma " + std::to_string(state.range(1)) +
                 tracking_label(state.range(2)));
}
BENCHMARK(BM_VoSequence128)
    ->Args({static_cast<int>(DetectorKind::fast), 0, 0})
    ->Args({static_cast<int>(DetectorKind::fast_dt), 0, 0})
    ->Args({static_cast<int>(DetectorKind::fast_dt), 20, 0})
    ->Args({static_cast<int>(DetectorKind::slipd), 0, 0})
    ->Args({static_cast<int>(DetectorKind::fast), 0, 1})
    ->Args({static_cast<int>(DetectorKind::fast_dt), 0, 1})
    ->Args({static_cast<int>(DetectorKind::fast_dt), 20, 1})
    ->Args({static_cast<int>(DetectorKind::fast), 0, 2})
    ->Args({static_cast<int>(DetectorKind::fast_dt), 0, 2})
    ->Args({static_cast<int>(DetectorKind::fast_dt), 20, 2})
    ->Unit(benchmark::kMillisecond);

// One tracking step (no re-detection) from a warmed-up state; args: LK window, pyramid levels,
// tracker (0 mite's, 1 OpenCV's).
void BM_VoTrackingStep128(benchmark::State& state) {
  cv::setNumThreads(1);
  const VoFixture& f = fixture(DetectorKind::fast_dt, 0.0);
  // Warmed up with the window under test: the pyramids carry a border as wide as the window.
  VoParams no_redetect = f.params;
  no_redetect.klt.window = static_cast<int>(state.range(0));
  no_redetect.klt.pyramid_levels = static_cast<int>(state.range(1));
  no_redetect.klt.tracker = state.range(2) == 1 ? KltTracker::opencv : KltTracker::mite;
  VoState warmed = initial_vo_state(no_redetect);
  for (int i = 0; i < 10; ++i) vo_step(warmed, f.frames[static_cast<std::size_t>(i)], f.scales[static_cast<std::size_t>(i)], no_redetect);
  no_redetect.min_tracked = 1;
  std::size_t tracked = 0;
  for (auto _ : state) {
    VoState vo = warmed;
    const VoStepResult step = vo_step(vo, f.frames[10], f.scales[10], no_redetect);
    benchmark::DoNotOptimize(step.pose);
    tracked = step.tracked;
  }
  state.counters["tracked"] = static_cast<double>(tracked);
  state.SetLabel(state.range(2) == 1 ? "OpenCV's LK" : "mite's LK");
}
// OpenCV's LK runs eight pixels of a window row at a time and the rest one by one: 15, 16, 21
// and 24 show what that costs; mite's runs every row in eight-pixel chunks. At 128 x 128 a third
// level is never built for a window of 16 or more (OpenCV stops at a level no wider than the
// window), so 21/3 is 21/2.
BENCHMARK(BM_VoTrackingStep128)
    ->Args({16, 3, 0})->Args({21, 3, 0})->Args({11, 2, 0})->Args({15, 2, 0})->Args({24, 3, 0})
    ->Args({16, 3, 1})->Args({21, 3, 1})->Args({11, 2, 1})->Args({15, 2, 1})->Args({24, 3, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mite::navigate
