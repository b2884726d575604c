// Scene validation names the entry and field; colours, the grey luma and texture swaps reach
// the pixels.
#include <gtest/gtest.h>

#include <memory>
#include <numbers>

#include "render/renderer.hpp"

namespace mite::render {
namespace {

Eigen::Isometry3d facing_card_at(double distance) {
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translate(Eigen::Vector3d(distance, 0.0, 0.0));
  at.rotate(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  return at;
}

CameraParams small_camera() {
  CameraParams camera;
  camera.intrinsics = {32, 32, 16.0, 16.0, 15.5, 15.5};
  return camera;
}

Scene flat_lit() {
  Scene scene;
  scene.lighting.ambient = 1.0;
  scene.lighting.diffuse = 0.0;
  scene.background = {0, 0, 0};
  return scene;
}

TEST(SceneValidate, NamesTheEntryAndField) {
  Scene scene;
  scene.textures.push_back(nullptr);
  scene.primitives.push_back(make_sphere(Eigen::Isometry3d::Identity(), 0.1, Material{}, 1));
  Material bad;
  bad.texture = 3;
  bad.colour = {0.5f, 1.5f, 0.5f};
  scene.primitives.push_back(make_box(Eigen::Isometry3d::Identity(), {0.1, -0.2, 0.1}, bad, 2));
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 2.0;
  scene.primitives.push_back(make_sphere(scaled, 0.1, Material{}, 3));
  scene.lighting.ambient = 2.0;
  const sim::Problems problems = scene.validate();
  const sim::Problems expected = {
      "primitives/1/dimensions/1: expected a number > 0, got -0.2",
      "primitives/1/material/colour/1: expected a number in [0, 1], got 1.5",
      "primitives/1/material/texture: expected an integer in [-1, 0], got 3",
      "primitives/2/world_from_object: expected a rotation (orthonormal, determinant +1)",
      "textures/0: expected an image, got none",
      "lighting/ambient: expected a number in [0, 1], got 2",
  };
  EXPECT_EQ(problems, expected);
  Image image;
  EXPECT_THROW(render_image(scene, small_camera(), Eigen::Isometry3d::Identity(),
                            PixelFormat::grey8, image),
               std::invalid_argument);
}

TEST(Colour, RgbChannelsAndIntegerLuma) {
  Scene scene = flat_lit();
  Material red;
  red.colour = {1.0f, 0.0f, 0.0f};
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translate(Eigen::Vector3d(1.0, 0.0, 0.0));
  scene.primitives.push_back(make_box(at, {0.5, 0.5, 0.5}, red, 1));
  Image rgb, grey;
  render_image(scene, small_camera(), Eigen::Isometry3d::Identity(), PixelFormat::rgb8, rgb);
  render_image(scene, small_camera(), Eigen::Isometry3d::Identity(), PixelFormat::grey8, grey);
  ASSERT_EQ(rgb.channels, 3);
  EXPECT_EQ(rgb.at(16, 16, 0), 255);
  EXPECT_EQ(rgb.at(16, 16, 1), 0);
  EXPECT_EQ(rgb.at(16, 16, 2), 0);
  EXPECT_EQ(grey.at(16, 16), (77 * 255 + 128) >> 8);
  EXPECT_EQ(grey.at(0, 0), 0);  // background
}

TEST(Textures, SwappingAnImageBetweenFramesIsSeen) {
  const auto render_with = [](std::shared_ptr<const Image> texture) {
    Scene scene = flat_lit();
    scene.textures.push_back(std::move(texture));
    scene.primitives.push_back(make_card(facing_card_at(1.0), 2.0, 2.0, 0, 1, 1));
    Image image;
    render_image(scene, small_camera(), Eigen::Isometry3d::Identity(), PixelFormat::grey8, image);
    return image.pixels;
  };
  const auto dark = render_with(std::make_shared<const Image>(make_image(8, 8, 1, 40)));
  const auto light = render_with(std::make_shared<const Image>(make_image(8, 8, 1, 200)));
  const auto dark_again = render_with(std::make_shared<const Image>(make_image(8, 8, 1, 40)));
  EXPECT_EQ(dark[16 * 32 + 16], 40);
  EXPECT_EQ(light[16 * 32 + 16], 200);
  EXPECT_EQ(dark, dark_again);
}

TEST(Textures, EveryBoxSideShowsItsImageUnmirroredAndUpright) {
  // Dark left half and dark bottom-right quadrant; light elsewhere.
  Image pattern = make_image(16, 16, 1, 230);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      if (x < 8 || y >= 8) pattern.at(x, y) = 20;
  Scene scene = flat_lit();
  scene.textures.push_back(std::make_shared<const Image>(pattern));
  Material material;
  material.colour = {1, 1, 1};
  material.texture = 0;
  scene.primitives.push_back(make_box(Eigen::Isometry3d::Identity(), {1.0, 1.0, 1.0}, material, 1));
  CameraParams camera;
  camera.intrinsics = {64, 64, 64.0, 64.0, 31.5, 31.5};  // the near face spans the middle 32 pixels
  for (int side = 0; side < 6; ++side) {
    // Look at the box from +x, +y, -x, -y (upright), then from above and below with image-up
    // along +y. Columns of the rotation: the camera's forward, left and up in the world.
    Eigen::Isometry3d eye = Eigen::Isometry3d::Identity();
    if (side < 4) {
      eye.rotate(Eigen::AngleAxisd(side * 0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()));
      eye.translate(Eigen::Vector3d(2.5, 0.0, 0.0));
      eye.rotate(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
    } else {
      const double down = side == 4 ? -1.0 : 1.0;  // forward along -z from above, +z from below
      eye.translation() = Eigen::Vector3d(0.0, 0.0, -2.5 * down);
      eye.linear() << 0, down, 0,
                      0, 0, 1,
                      down, 0, 0;
    }
    Image image;
    render_image(scene, camera, eye, PixelFormat::grey8, image);
    EXPECT_LT(image.at(24, 24), 60) << "side " << side << ": top-left should be dark";
    EXPECT_GT(image.at(39, 24), 200) << "side " << side << ": top-right should be light";
    EXPECT_LT(image.at(39, 39), 60) << "side " << side << ": bottom-right should be dark";
  }
}

TEST(Lighting, FacesTurnedToTheLightAreBrighter) {
  Scene scene;
  scene.lighting.direction_to_light = {-1.0, 0.0, 0.0};  // towards the camera
  scene.lighting.ambient = 0.2;
  scene.lighting.diffuse = 0.8;
  Material white;
  white.colour = {1, 1, 1};
  scene.primitives.push_back(make_card(facing_card_at(1.0), 2.0, 2.0, -1, 1, 0));
  scene.primitives.back().material = white;
  Image lit, side_lit;
  render_image(scene, small_camera(), Eigen::Isometry3d::Identity(), PixelFormat::grey8, lit);
  scene.lighting.direction_to_light = {-1.0, 0.0, 1.0};  // 45 degrees off the normal
  render_image(scene, small_camera(), Eigen::Isometry3d::Identity(), PixelFormat::grey8, side_lit);
  EXPECT_EQ(lit.at(16, 16), 255);
  EXPECT_NEAR(side_lit.at(16, 16), 255.0 * (0.2 + 0.8 * std::sqrt(0.5)), 1.0);
}

}  // namespace
}  // namespace mite::render
