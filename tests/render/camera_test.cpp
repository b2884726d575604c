// The pinhole model and the rasteriser agree: a marker at a known 3-D point lands where
// project() says, within half a pixel; validation names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "render/camera.hpp"
#include "render/renderer.hpp"

namespace mite::render {
namespace {

Eigen::Isometry3d pose(const Eigen::Vector3d& position, double yaw, double pitch) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate(position);
  p.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  p.rotate(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  return p;
}

// Intensity-weighted centroid of all pixels brighter than the black background.
Eigen::Vector2d bright_centroid(const Image& image) {
  double sum = 0, su = 0, sv = 0;
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const double value = image.at(u, v);
      sum += value;
      su += value * u;
      sv += value * v;
    }
  EXPECT_GT(sum, 0.0) << "marker not visible";
  return {su / sum, sv / sum};
}

Scene marker_scene(const Eigen::Vector3d& point, double radius) {
  Scene scene;
  scene.background = {0, 0, 0};
  scene.lighting.ambient = 1.0;
  scene.lighting.diffuse = 0.0;
  Material white;
  white.colour = {1, 1, 1};
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translate(point);
  scene.primitives.push_back(make_sphere(at, radius, white, 1));
  return scene;
}

TEST(Project, AxisConventionLooksAlongBodyX) {
  const PinholeIntrinsics k{128, 96, 100.0, 110.0, 60.0, 50.0};
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const auto centre = project(k, identity, {2.0, 0.0, 0.0});
  ASSERT_TRUE(centre);
  EXPECT_DOUBLE_EQ(centre->x(), 60.0);
  EXPECT_DOUBLE_EQ(centre->y(), 50.0);
  // Body +y (left) moves the pixel left; body +z (up) moves it up (smaller row).
  const auto left_up = project(k, identity, {2.0, 0.2, 0.4});
  ASSERT_TRUE(left_up);
  EXPECT_DOUBLE_EQ(left_up->x(), 60.0 - 100.0 * 0.1);
  EXPECT_DOUBLE_EQ(left_up->y(), 50.0 - 110.0 * 0.2);
  EXPECT_FALSE(project(k, identity, {-1.0, 0.0, 0.0}));
  EXPECT_FALSE(project(k, identity, {0.0, 1.0, 0.0}));
}

TEST(Project, FieldOfViewSpansTheImageEdgeToEdge) {
  const PinholeIntrinsics k = intrinsics_from_fov({128, 64, 90.0});
  EXPECT_DOUBLE_EQ(k.fx, 64.0);
  EXPECT_DOUBLE_EQ(k.cx, 63.5);
  EXPECT_DOUBLE_EQ(k.cy, 31.5);
  // A ray 45 degrees to the right hits the right edge of the last column.
  const auto edge = project(k, Eigen::Isometry3d::Identity(), {1.0, -1.0, 0.0});
  ASSERT_TRUE(edge);
  EXPECT_NEAR(edge->x(), 127.5, 1e-12);
}

struct MarkerCase {
  int width, height;
  double fx, fy, cx, cy;
  Eigen::Vector3d point;
};

TEST(Render, MarkerLandsWithinHalfAPixelOfItsProjection) {
  const Eigen::Isometry3d camera_pose = pose({0.1, -0.2, 0.3}, 0.4, 0.2);
  const MarkerCase cases[] = {
      {128, 128, 64.0, 64.0, 63.5, 63.5, {0, 0, 0}},
      {128, 128, 80.0, 72.0, 50.2, 70.7, {0, 0, 0}},
      {1241, 376, 718.856, 718.856, 607.1928, 185.2157, {0, 0, 0}},  // KITTI sequence 0
      {97, 61, 55.0, 55.0, 48.0, 30.0, {0, 0, 0}},
  };
  int markers_checked = 0;
  Eigen::Vector2d signed_error_sum = Eigen::Vector2d::Zero();
  for (const MarkerCase& c : cases) {
    CameraParams camera;
    camera.intrinsics = {c.width, c.height, c.fx, c.fy, c.cx, c.cy};
    // Markers in several parts of the image, at several depths.
    const Eigen::Vector3d body_points[] = {
        {2.0, 0.0, 0.0}, {3.0, 0.8, -0.5}, {1.5, -0.5, 0.3}, {4.0, -1.2, 1.0}, {2.5, 0.9, 0.6}};
    for (const Eigen::Vector3d& body : body_points) {
      const Eigen::Vector3d world = camera_pose * body;
      const auto expected = project(camera.intrinsics, camera_pose, world);
      ASSERT_TRUE(expected);
      if (expected->x() < 3 || expected->y() < 3 || expected->x() > c.width - 4 ||
          expected->y() > c.height - 4)
        continue;
      // A sphere about 3 pixels across: big enough to cover whole pixels, symmetric about
      // its centre so the centroid estimates the projected centre.
      const double radius = 1.5 * body.x() / c.fx;
      Image image;
      render_image(marker_scene(world, radius), camera, camera_pose, PixelFormat::grey8, image);
      const Eigen::Vector2d found = bright_centroid(image);
      EXPECT_NEAR(found.x(), expected->x(), 0.5) << c.width << "x" << c.height;
      EXPECT_NEAR(found.y(), expected->y(), 0.5) << c.width << "x" << c.height;
      signed_error_sum += found - *expected;
      ++markers_checked;
    }
  }
  EXPECT_EQ(markers_checked, 20);
  // Errors come from covering whole pixels and average out; a systematic offset (the classic
  // half-pixel or flipped-row mistake) would not.
  EXPECT_LT((signed_error_sum / markers_checked).cwiseAbs().maxCoeff(), 0.15);
}

TEST(Validate, NamesTheField) {
  CameraParams camera;
  camera.intrinsics.width = 0;
  camera.intrinsics.height = 5000;
  camera.intrinsics.fx = -1.0;
  camera.far_m = camera.near_m;
  const sim::Problems problems = camera.validate();
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_EQ(problems[0], "intrinsics/width: expected an integer in [1, 4096], got 0");
  EXPECT_EQ(problems[1], "intrinsics/height: expected an integer in [1, 4096], got 5000");
  EXPECT_EQ(problems[2], "intrinsics/fx: expected a number > 0, got -1");
  EXPECT_EQ(problems[3], "far_m: expected a number > 0.005, got 0.005");
  EXPECT_TRUE(CameraParams{}.validate().empty());
  const sim::Problems fov = FieldOfView{128, 128, 180.0}.validate();
  ASSERT_EQ(fov.size(), 1u);
  EXPECT_EQ(fov[0], "horizontal_deg: expected a number in (0, 180), got 180");
  EXPECT_THROW(intrinsics_from_fov({128, 128, 0.0}), std::invalid_argument);
}

TEST(Render, RefusesAnInvalidCamera) {
  CameraParams camera;
  camera.intrinsics.width = 0;
  Image image;
  try {
    render_image(Scene{}, camera, Eigen::Isometry3d::Identity(), PixelFormat::grey8, image);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics/width: expected an integer in [1, 4096], got 0"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mite::render
