// A whole exposure: render + noise + hash + count, reproducible from (seed, stream name), and
// independent between cameras.
#include <gtest/gtest.h>

#include "render/demo_scene.hpp"
#include "render/exposure.hpp"

namespace mite::render {
namespace {

CameraConfig noisy_camera() {
  CameraConfig config;
  config.camera.intrinsics = intrinsics_from_fov({96, 64, 80.0});
  config.noise.random_walk = {true, 10.0, 30.0};
  config.noise.fixed_offset_sigma = 2.0;
  return config;
}

std::vector<std::uint64_t> three_frames(std::uint64_t seed, std::string_view prefix) {
  const Scene scene = make_demo_scene(7);
  const CameraConfig config = noisy_camera();
  CameraState state = start_camera(config, seed, prefix);
  std::vector<std::uint64_t> hashes;
  Image frame;
  for (int i = 0; i < 3; ++i) {
    const Exposure exposure = expose(scene, config, state, demo_camera_pose(), frame);
    EXPECT_EQ(exposure.counts.pixels_read, 96u * 64u);
    EXPECT_EQ(exposure.frame_hash, frame_hash(frame));
    hashes.push_back(exposure.frame_hash);
  }
  return hashes;
}

TEST(Exposure, SameSeedAndNameSameFramesOthersDiffer) {
  const auto a = three_frames(1, "robot/0/camera");
  EXPECT_EQ(a, three_frames(1, "robot/0/camera"));
  EXPECT_NE(a, three_frames(2, "robot/0/camera"));
  EXPECT_NE(a, three_frames(1, "robot/1/camera"));
  // The scene is still, but the noise is drawn afresh every frame.
  EXPECT_NE(a[0], a[1]);
  EXPECT_NE(a[1], a[2]);
}

TEST(Exposure, CleanCopyIsTheNoiseFreeRender) {
  const Scene scene = make_demo_scene(7);
  const CameraConfig config = noisy_camera();
  CameraState state = start_camera(config, 3, "robot/0/camera");
  Image frame, clean, reference;
  expose(scene, config, state, demo_camera_pose(), frame, &clean);
  render_image(scene, config.camera, demo_camera_pose(), PixelFormat::grey8, reference);
  EXPECT_EQ(clean.pixels, reference.pixels);
  EXPECT_NE(frame.pixels, clean.pixels);
}

TEST(Exposure, InvalidConfigNamesTheField) {
  CameraConfig config;
  config.camera.intrinsics.height = 0;
  config.noise.gaussian_sigma = -3.0;
  const sim::Problems problems = config.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "camera/intrinsics/height: expected an integer in [1, 4096], got 0");
  EXPECT_EQ(problems[1], "noise/gaussian_sigma: expected a number in [0, 255], got -3");
  EXPECT_THROW(start_camera(config, 1, "robot/0/camera"), std::invalid_argument);
}

}  // namespace
}  // namespace mite::render
