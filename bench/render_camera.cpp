// Frames per second of the demo world (ground, ten textured obstacles, three cards) through
// the one process context. The camera turns a little every frame, as on a moving robot.
#include <benchmark/benchmark.h>

#include "render/coverage_bound.hpp"
#include "render/demo_scene.hpp"
#include "render/noise.hpp"
#include "render/renderer.hpp"

namespace {

using namespace mite::render;

Eigen::Isometry3d turning_pose(std::int64_t frame) {
  Eigen::Isometry3d pose = demo_camera_pose();
  pose.rotate(Eigen::AngleAxisd(0.002 * static_cast<double>(frame % 200), Eigen::Vector3d::UnitZ()));
  return pose;
}

CameraParams camera_of(int width, int height) {
  CameraParams camera;
  camera.intrinsics = intrinsics_from_fov({width, height, 90.0});
  return camera;
}

// Grey frames of `scene` at range(0) x range(1), the camera turning a little each frame.
void render_grey_frames(benchmark::State& state, const Scene& scene) {
  const CameraParams camera = camera_of(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  Image image;
  std::int64_t frame = 0;
  for (auto _ : state) {
    render_image(scene, camera, turning_pose(frame++), PixelFormat::grey8, image);
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}

void BM_RenderGrey(benchmark::State& state) { render_grey_frames(state, make_demo_scene(7)); }
BENCHMARK(BM_RenderGrey)->Args({128, 128})->Args({1241, 376})->Unit(benchmark::kMicrosecond);

// Where the time goes: the same frame with no primitives (the fixed cost of an exposure), and
// with every texture removed (geometry and lighting only).
void BM_RenderGreyEmptyScene(benchmark::State& state) {
  Scene scene;
  const CameraParams camera = camera_of(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  Image image;
  std::int64_t frame = 0;
  for (auto _ : state) {
    render_image(scene, camera, turning_pose(frame++), PixelFormat::grey8, image);
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderGreyEmptyScene)->Args({128, 128})->Unit(benchmark::kMicrosecond);

void BM_RenderGreyUntextured(benchmark::State& state) {
  Scene scene = make_demo_scene(7);
  for (Primitive& primitive : scene.primitives) primitive.material.texture = -1;
  const CameraParams camera = camera_of(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  Image image;
  std::int64_t frame = 0;
  for (auto _ : state) {
    render_image(scene, camera, turning_pose(frame++), PixelFormat::grey8, image);
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderGreyUntextured)->Args({128, 128})->Unit(benchmark::kMicrosecond);

void BM_RenderLabelsWithDepth(benchmark::State& state) {
  const Scene scene = make_demo_scene(7);
  const CameraParams camera = camera_of(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  LabelImage labels;
  std::int64_t frame = 0;
  for (auto _ : state) {
    render_labels(scene, camera, turning_pose(frame++), true, labels);
    benchmark::DoNotOptimize(labels.object_id.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderLabelsWithDepth)->Args({128, 128})->Args({1241, 376})->Unit(benchmark::kMicrosecond);

// Render, then the paper's dynamic noise (L = 30): the whole cost of one noisy exposure.
void BM_RenderGreyWithWalkNoise(benchmark::State& state) {
  const Scene scene = make_demo_scene(7);
  const CameraParams camera = camera_of(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  NoiseParams noise;
  noise.random_walk = {true, 15.0, 30.0};
  mite::sim::RandomStream pattern_stream(7, "bench/camera/fixed_pattern");
  mite::sim::RandomStream stream(7, "bench/camera/noise");
  NoiseState noise_state = start_noise(camera.intrinsics.width, camera.intrinsics.height, noise, pattern_stream);
  Image image;
  std::int64_t frame = 0;
  for (auto _ : state) {
    render_image(scene, camera, turning_pose(frame++), PixelFormat::grey8, image);
    apply_noise(image, noise, noise_state, stream);
    benchmark::DoNotOptimize(image.pixels.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderGreyWithWalkNoise)->Args({128, 128})->Args({1241, 376})->Unit(benchmark::kMicrosecond);

// The label pass as a run makes it for the classifier: drawn only inside the cards' covered
// boxes (render_labels' `within`), against the full pass of the same frames, at the explore
// mission's 160 x 160.
void BM_RenderLabels(benchmark::State& state) {
  const Scene scene = make_demo_scene(7);
  const CameraParams camera = camera_of(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const bool cards_only = state.range(2) != 0;
  LabelImage labels;
  std::int64_t frame = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d pose = turning_pose(frame++);
    PixelBox cards;
    if (cards_only)
      for (const auto& p : scene.primitives)
        if (p.class_id > 0)
          if (const auto box = covered_box(p, camera, pose)) cards = cards.united(*box);
    render_labels(scene, camera, pose, false, labels, cards_only ? &cards : nullptr);
    benchmark::DoNotOptimize(labels.object_id.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderLabels)->Args({160, 160, 0})->Args({160, 160, 1})->Unit(benchmark::kMicrosecond);

// The demo world plus a copy of every primitive 200 m away (beyond the far plane, 50 m), against
// the demo world alone: primitives out of the view volume are skipped before they reach GL.
void BM_RenderGreyBeyondTheFarPlane(benchmark::State& state) {
  const bool with_copies = state.range(2) != 0;
  Scene scene = make_demo_scene(7);
  if (with_copies) {
    const std::size_t n = scene.primitives.size();
    for (std::size_t i = 0; i < n; ++i) {
      Primitive copy = scene.primitives[i];
      copy.world_from_object.pretranslate(Eigen::Vector3d(200.0, 200.0, 0.0));
      scene.primitives.push_back(copy);
    }
  }
  render_grey_frames(state, scene);
}
BENCHMARK(BM_RenderGreyBeyondTheFarPlane)->Args({160, 160, 0})->Args({160, 160, 1})->Unit(benchmark::kMicrosecond);

void BM_FrameHash(benchmark::State& state) {
  const Image image = make_image(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 1, 77);
  for (auto _ : state) benchmark::DoNotOptimize(frame_hash(image));
}
BENCHMARK(BM_FrameHash)->Args({128, 128})->Args({1241, 376})->Unit(benchmark::kMicrosecond);

}  // namespace
