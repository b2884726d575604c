// The coverage bound never undercounts the label pass (it lets the classifier skip the pass
// when no card can be big enough), and is tight enough to be useful.
#include <gtest/gtest.h>

#include <numbers>

#include "render/coverage_bound.hpp"
#include "render/label_stats.hpp"
#include "render/renderer.hpp"
#include "sim/random.hpp"

namespace mite::render {
namespace {

std::uint64_t rendered_pixels(const Primitive& p, const CameraParams& camera, const Eigen::Isometry3d& pose) {
  Scene scene;
  scene.primitives.push_back(p);
  LabelImage labels;
  render_labels(scene, camera, pose, false, labels);
  for (const auto& c : object_coverage(labels))
    if (c.object_id == p.object_id) return c.pixels;
  return 0;
}

Eigen::Isometry3d random_pose(sim::RandomStream& r, double spread) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(r.uniform(-0.5, 3.0), r.uniform(-spread, spread), r.uniform(-spread, spread)));
  const Eigen::Vector3d axis = Eigen::Vector3d(r.normal(), r.normal(), r.normal()).normalized();
  pose.rotate(Eigen::AngleAxisd(r.uniform(0.0, 2.0 * std::numbers::pi), axis));
  return pose;
}

// Shape `trial % 6` of the scene's six, of random size (edges up to `size` m) and pose.
Primitive random_primitive(sim::RandomStream& r, int trial, double spread, double size) {
  const Material plain;
  const Eigen::Isometry3d at = random_pose(r, spread);
  const double a = r.uniform(0.02, size), b = r.uniform(0.02, size), c = r.uniform(0.02, size);
  switch (trial % 6) {
    case 0: return make_box(at, {a, b, c}, plain, 5);
    case 1: return make_sphere(at, a / 2, plain, 5);
    case 2: return make_cylinder(at, a / 2, b, plain, 5);
    case 3: return make_capsule(at, a / 2, b, plain, 5);
    case 4: return make_card(at, a, b, -1, 5, 3);
    default: return make_plane(at, a, b, plain, 5);
  }
}

TEST(CoverageBound, NeverBelowTheLabelPassForAnyShapeOrPose) {
  CameraParams camera;
  camera.intrinsics = {96, 64, 48.0, 48.0, 47.5, 31.5};
  sim::RandomStream r(11, "test/coverage_bound");
  int seen = 0, skipped = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const Primitive p = random_primitive(r, trial, 1.5, 0.6);
    const Eigen::Isometry3d camera_pose = random_pose(r, 0.2).inverse() * random_pose(r, 0.2);
    const std::uint64_t drawn = rendered_pixels(p, camera, camera_pose);
    const std::uint64_t bound = max_pixels_covered(p, camera, camera_pose);
    EXPECT_GE(bound, drawn) << "trial " << trial;
    seen += drawn > 0;
    skipped += bound == 0;
  }
  // Both cases occur, so the property was tried where it matters.
  EXPECT_GE(seen, 40);
  EXPECT_GE(skipped, 40);
}

TEST(CoverageBound, ACardAheadIsBoundedByItsRectangleAndNothingBehindOrBesideCounts) {
  CameraParams camera;
  camera.intrinsics = {160, 120, 200.0, 200.0, 79.5, 59.5};
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translate(Eigen::Vector3d(2.0, 0.1, -0.05));
  at.rotate(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  const Primitive card = make_card(at, 0.4, 0.3, -1, 7, 2);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  // 40 x 30 pixels drawn; the bound adds one pixel on every side: 42 x 32.
  EXPECT_EQ(rendered_pixels(card, camera, identity), 1200u);
  EXPECT_EQ(max_pixels_covered(card, camera, identity), 42u * 32u);
  Eigen::Isometry3d turned_away = identity;
  turned_away.rotate(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(max_pixels_covered(card, camera, turned_away), 0u);
  Eigen::Isometry3d looking_left = identity;  // from 1 m to the right: the card is 2 m off-axis
  looking_left.translate(Eigen::Vector3d(0.0, -1.0, 0.0));
  looking_left.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(max_pixels_covered(card, camera, looking_left), 0u);
  // Straddling the near plane: the whole image, the only safe answer.
  Eigen::Isometry3d inside = identity;
  inside.translate(Eigen::Vector3d(2.0, 0.1, -0.05));
  inside.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(max_pixels_covered(card, camera, inside), 160u * 120u);
}

// The renderer skips a primitive may_reach_view rejects: nothing of it may lie in the view volume.
TEST(CoverageBound, APrimitiveSkippedAsOutOfViewHasNoPointInTheImage) {
  CameraParams camera;
  camera.intrinsics = {96, 64, 48.0, 48.0, 47.5, 31.5};
  camera.far_m = 4.0;  // so the far plane is tested too
  sim::RandomStream r(13, "test/view_bounds/cull");
  int skipped = 0, kept = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Primitive p = random_primitive(r, trial, 2.5, 0.8);
    const Eigen::Isometry3d camera_pose = random_pose(r, 0.3).inverse() * random_pose(r, 0.3);
    const Eigen::Matrix4d clip_from_object = gl_projection(camera) * gl_view(camera_pose) * p.world_from_object.matrix();
    if (may_reach_view(p, clip_from_object)) {
      ++kept;
      continue;
    }
    ++skipped;
    // Its whole bounding box, sampled on a grid: no point lies inside the view volume.
    const Eigen::Vector3d& d = p.dimensions;
    Eigen::Vector3d h = d / 2.0;  // box, and the card's and plane's extents below
    if (p.shape == Shape::sphere) h = {d.x(), d.x(), d.x()};
    if (p.shape == Shape::cylinder) h = {d.x(), d.x(), d.z() / 2.0};
    if (p.shape == Shape::capsule) h = {d.x(), d.x(), d.z() / 2.0 + d.x()};
    if (p.shape == Shape::card) h = {0.0, d.y() / 2.0, d.z() / 2.0};
    if (p.shape == Shape::plane) h = {d.x() / 2.0, d.y() / 2.0, 0.0};
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; ++j)
        for (int k = 0; k <= 8; ++k) {
          const Eigen::Vector3d local(h.x() * (i / 4.0 - 1.0), h.y() * (j / 4.0 - 1.0), h.z() * (k / 4.0 - 1.0));
          const Eigen::Vector4d clip = clip_from_object * local.homogeneous();
          const bool inside = std::abs(clip.x()) <= clip.w() && std::abs(clip.y()) <= clip.w() && std::abs(clip.z()) <= clip.w();
          ASSERT_FALSE(inside) << "trial " << trial << " point " << i << ", " << j << ", " << k;
        }
  }
  EXPECT_GE(skipped, 100);
  EXPECT_GE(kept, 100);
}

}  // namespace
}  // namespace mite::render
