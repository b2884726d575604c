// A label pass drawn only inside the cards' covered boxes agrees with the full pass on every
// card pixel (the run draws it so for the classifier; the renderer's other shortcut, skipping
// primitives out of view, is tested in coverage_bound_test.cpp).
#include <gtest/gtest.h>

#include "render/coverage_bound.hpp"
#include "render/demo_scene.hpp"
#include "render/renderer.hpp"
#include "sim/random.hpp"

namespace mite::render {
namespace {

TEST(ViewBounds, LabelsDrawnWithinTheCardsBoxesAreExactOnEveryCard) {
  const Scene scene = make_demo_scene(7);
  CameraParams camera;
  camera.intrinsics = intrinsics_from_fov({160, 120, 90.0});
  sim::RandomStream r(5, "test/view_bounds/labels");
  int with_cards = 0, smaller_than_the_image = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Eigen::Isometry3d pose = demo_camera_pose();
    pose.rotate(Eigen::AngleAxisd(r.uniform(-0.8, 0.8), Eigen::Vector3d::UnitZ()));
    pose.translate(Eigen::Vector3d(r.uniform(-0.5, 1.5), r.uniform(-0.5, 0.5), 0.0));
    PixelBox cards;
    for (const auto& p : scene.primitives)
      if (p.class_id > 0)
        if (const auto box = covered_box(p, camera, pose)) cards = cards.united(*box);
    LabelImage full, within;
    render_labels(scene, camera, pose, true, full);
    render_labels(scene, camera, pose, true, within, &cards);
    const int w = camera.intrinsics.width;
    int card_pixels = 0;
    for (int y = 0; y < camera.intrinsics.height; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const bool inside = x >= cards.x0 && x <= cards.x1 && y >= cards.y0 && y <= cards.y1;
        if (full.class_id[i] > 0) {
          ++card_pixels;
          ASSERT_TRUE(inside) << "trial " << trial << ": a card pixel outside the cards' box at " << x << ", " << y;
        }
        if (inside) {
          ASSERT_EQ(within.object_id[i], full.object_id[i]) << "trial " << trial << " at " << x << ", " << y;
          ASSERT_EQ(within.class_id[i], full.class_id[i]) << "trial " << trial << " at " << x << ", " << y;
          ASSERT_EQ(within.depth_m[i], full.depth_m[i]) << "trial " << trial << " at " << x << ", " << y;
        } else {
          ASSERT_EQ(within.object_id[i], 0u) << "trial " << trial << " at " << x << ", " << y;
        }
      }
    with_cards += card_pixels > 0;
    smaller_than_the_image += card_pixels > 0 && cards.pixels() < full.object_id.size() / 2;
  }
  // Both the exact pixels and the saving were exercised.
  EXPECT_GE(with_cards, 20);
  EXPECT_GE(smaller_than_the_image, 10);
}

}  // namespace
}  // namespace mite::render
