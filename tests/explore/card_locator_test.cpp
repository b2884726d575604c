#include "autonomy/explore/card_locator.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace mite::explore {
namespace {

GroundCamera make_camera(int width, int height, double fx) {
  GroundCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = fx;
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  return c;
}

// A camera 6 cm above the ground at (0.4, -0.3), turned 30 degrees left of +x, level.
Eigen::Isometry3d camera_pose() {
  const double yaw = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d forward{std::cos(yaw), std::sin(yaw), 0}, right{std::sin(yaw), -std::cos(yaw), 0};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  pose.linear().col(2) = forward;
  pose.translation() = Eigen::Vector3d(0.4, -0.3, 0.06);
  return pose;
}

// The box an ideal renderer gives a card facing the camera: the pixels whose centres fall inside
// the projection of its true corners (pinhole model, pixel centres at integers).
PixelBox ideal_box(const GroundCamera& camera, const Eigen::Vector3d& centre_in_camera, double side_m) {
  double u_lo = 1e9, u_hi = -1e9, v_lo = 1e9, v_hi = -1e9;
  for (const double dx : {-0.5, 0.5}) {
    for (const double dy : {-0.5, 0.5}) {
      const Eigen::Vector3d corner = centre_in_camera + Eigen::Vector3d(dx * side_m, dy * side_m, 0);
      const double u = camera.fx * corner.x() / corner.z() + camera.cx, v = camera.fy * corner.y() / corner.z() + camera.cy;
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
    }
  }
  return {static_cast<int>(std::ceil(u_lo)), static_cast<int>(std::ceil(v_lo)), static_cast<int>(std::floor(u_hi)),
          static_cast<int>(std::floor(v_hi))};
}

TEST(CardLocator, IdealCardAtOneMetreWithinTwoCentimetres) {
  const GroundCamera camera = make_camera(640, 480, 600);  // a 0.12 m card at 1 m spans 72 pixels
  const Eigen::Isometry3d pose = camera_pose();
  for (const Eigen::Vector3d& in_camera : {Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.15, -0.05, 1.0),
                                           Eigen::Vector3d(-0.2, 0.03, 0.97)}) {
    const CardFix fix = locate_card(camera, pose, ideal_box(camera, in_camera, 0.12), 0.12);
    EXPECT_LT((fix.position_m - pose * in_camera).norm(), 0.02) << in_camera.transpose();
    EXPECT_NEAR(fix.distance_m, in_camera.norm(), 0.02);
    EXPECT_EQ(fix.ops.macs_fp32, 15);
  }
}

TEST(CardLocator, MiteCameraErrorIsBoundedByOnePixelOfWidth) {
  const GroundCamera camera = make_camera(128, 128, 64);  // the example's 90-degree camera
  const Eigen::Isometry3d pose = camera_pose();
  for (const double depth : {0.3, 0.5, 0.8}) {
    const Eigen::Vector3d in_camera{0.05, 0.0, depth};
    const double width_px = 64 * 0.12 / depth;
    // One pixel of width quantisation moves the depth by at most depth / (width_px - 1); the
    // bearing by half a pixel each way, depth / fx / 2 per axis.
    const double bound = depth / (width_px - 1) + depth / 64.0;
    const CardFix fix = locate_card(camera, pose, ideal_box(camera, in_camera, 0.12), 0.12);
    EXPECT_LT((fix.position_m - pose * in_camera).norm(), bound) << depth;
  }
}

TEST(CardLocator, HalfTheWidthIsTwiceTheDistance) {
  const GroundCamera camera = make_camera(128, 128, 64);
  const PixelBox near{60, 60, 79, 79};  // 20 pixels
  const PixelBox far{65, 65, 74, 74};   // 10 pixels, same centre
  const CardFix a = locate_card(camera, Eigen::Isometry3d::Identity(), near, 0.12);
  const CardFix b = locate_card(camera, Eigen::Isometry3d::Identity(), far, 0.12);
  EXPECT_NEAR(a.position_m.z(), 64 * 0.12 / 20, 1e-12);
  EXPECT_NEAR(b.position_m.z(), 2 * a.position_m.z(), 1e-12);
  EXPECT_NEAR(b.position_m.x() / b.position_m.z(), (69.5 - 63.5) / 64, 1e-12);  // the bearing
  EXPECT_NEAR(a.position_m.x() / a.position_m.z(), b.position_m.x() / b.position_m.z(), 1e-12);
}

// An upright 0.2 m card 0.6 m ahead, turned 60 degrees about the vertical (in camera axes: about
// y): its box is half as wide, so its width places it about twice as far; its height (the nearer
// edge's, the taller one) places it within half its width of the centre's depth, plus a pixel.
TEST(CardLocator, ACardSeenFromTheSideIsPlacedByItsHeight) {
  const GroundCamera camera = make_camera(160, 160, 80);  // explore.json's camera
  const Eigen::Isometry3d pose = camera_pose();
  const Eigen::Vector3d centre{0.05, 0.0, 0.6};
  const double side = 0.2, turn = 60.0 * M_PI / 180.0;
  double u_lo = 1e9, u_hi = -1e9, v_lo = 1e9, v_hi = -1e9;
  for (const double dx : {-0.5, 0.5})
    for (const double dy : {-0.5, 0.5}) {
      const Eigen::Vector3d corner = centre + Eigen::Vector3d(dx * side * std::cos(turn), dy * side, dx * side * std::sin(turn));
      const double u = camera.fx * corner.x() / corner.z() + camera.cx, v = camera.fy * corner.y() / corner.z() + camera.cy;
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
    }
  const PixelBox box{static_cast<int>(std::ceil(u_lo)), static_cast<int>(std::ceil(v_lo)), static_cast<int>(std::floor(u_hi)),
                     static_cast<int>(std::floor(v_hi))};
  const CardFix by_width = locate_card(camera, pose, box, side);
  const CardFix by_height = locate_card(camera, pose, box, side, side);
  EXPECT_GT(by_width.distance_m, 1.6 * centre.norm());
  const double pixel = centre.z() / (80 * side / centre.z() - 1);  // one pixel of height at this depth
  EXPECT_LT((by_height.position_m - pose * centre).norm(), 0.5 * side * std::sin(turn) + pixel);
  EXPECT_EQ(by_height.ops.macs_fp32, by_width.ops.macs_fp32);
  EXPECT_EQ(by_height.ops.elementwise_ops, by_width.ops.elementwise_ops);
}

TEST(CardLocator, InvertedBoxIsOnePixelWideNotBehindTheCamera) {
  const GroundCamera camera = make_camera(128, 128, 64);
  const CardFix fix = locate_card(camera, Eigen::Isometry3d::Identity(), {70, 60, 68, 61}, 0.12);
  EXPECT_NEAR(fix.position_m.z(), 64 * 0.12, 1e-12);
  EXPECT_TRUE(fix.position_m.allFinite());
}

}  // namespace
}  // namespace mite::explore
