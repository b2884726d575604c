#include "autonomy/explore/target_finder.hpp"

#include <gtest/gtest.h>

namespace mite::explore {
namespace {

Sighting seen(sim::Time t, int class_id, double confidence, const Eigen::Vector3d& at) {
  return {t, class_id, confidence, at};
}

TEST(TargetFinder, ConfirmsOnTheKthAgreeingSightingNotBefore) {
  FinderState state;
  const FinderParams params;  // k = 3
  EXPECT_FALSE(add_sighting(state, seen(1, 7, 0.9, {1.0, 0.0, 0.06}), params).newly_found);
  EXPECT_FALSE(add_sighting(state, seen(2, 7, 0.8, {1.1, 0.0, 0.06}), params).newly_found);
  EXPECT_TRUE(state.found.empty());
  const FinderStep third = add_sighting(state, seen(3, 7, 0.7, {1.0, 0.2, 0.06}), params);
  ASSERT_TRUE(third.newly_found);
  EXPECT_EQ(third.newly_found->time, 3);
  EXPECT_EQ(third.newly_found->class_id, 7);
  EXPECT_EQ(third.newly_found->sightings, 3);
  EXPECT_NEAR(third.newly_found->position_m.x(), 3.1 / 3, 1e-12);
  EXPECT_NEAR(third.newly_found->position_m.y(), 0.2 / 3, 1e-12);  // the mean of the three
  EXPECT_TRUE(state.pending.empty());
  ASSERT_EQ(state.found.size(), 1u);
  // Later sightings of the found card add to it and find nothing new.
  EXPECT_FALSE(add_sighting(state, seen(4, 7, 0.9, {1.0, 0.1, 0.06}), params).newly_found);
  EXPECT_EQ(state.found[0].sightings, 4);
  EXPECT_TRUE(state.pending.empty());
  EXPECT_GT(third.ops.comparisons, 0);
}

TEST(TargetFinder, IgnoresLowConfidence) {
  FinderState state;
  FinderParams params;
  params.frames_to_confirm = 2;
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(add_sighting(state, seen(i, 1, 0.59, {0, 0, 0}), params).newly_found);
  EXPECT_TRUE(state.pending.empty());
  EXPECT_FALSE(add_sighting(state, seen(5, 1, 0.6, {0, 0, 0}), params).newly_found);  // at the threshold: counts
  EXPECT_TRUE(add_sighting(state, seen(6, 1, 0.61, {0, 0, 0}), params).newly_found);
}

TEST(TargetFinder, SameClassFarApartStaysSeparate) {
  FinderState state;
  const FinderParams params;
  const Eigen::Vector3d a{0.0, 0.0, 0.06}, b{2.0, 0.0, 0.06};
  EXPECT_FALSE(add_sighting(state, seen(1, 4, 0.9, a), params).newly_found);
  EXPECT_FALSE(add_sighting(state, seen(2, 4, 0.9, b), params).newly_found);
  EXPECT_FALSE(add_sighting(state, seen(3, 4, 0.9, a), params).newly_found);
  EXPECT_FALSE(add_sighting(state, seen(4, 4, 0.9, b), params).newly_found);
  EXPECT_EQ(state.pending.size(), 2u);
  const FinderStep first = add_sighting(state, seen(5, 4, 0.9, a), params);
  ASSERT_TRUE(first.newly_found);
  EXPECT_TRUE(first.newly_found->position_m.isApprox(a));
  const FinderStep second = add_sighting(state, seen(6, 4, 0.9, b), params);
  ASSERT_TRUE(second.newly_found);
  EXPECT_TRUE(second.newly_found->position_m.isApprox(b));
  EXPECT_EQ(state.found.size(), 2u);
}

TEST(TargetFinder, OtherClassesDoNotJoinAndDoNotReset) {
  FinderState state;
  const FinderParams params;
  const Eigen::Vector3d at{1.0, 1.0, 0.06};
  add_sighting(state, seen(1, 2, 0.9, at), params);
  add_sighting(state, seen(2, 3, 0.9, at), params);  // the classifier disagrees once
  add_sighting(state, seen(3, 2, 0.9, at), params);
  EXPECT_EQ(state.pending.size(), 2u);
  const FinderStep step = add_sighting(state, seen(4, 2, 0.9, at), params);
  ASSERT_TRUE(step.newly_found);
  EXPECT_EQ(step.newly_found->class_id, 2);
  ASSERT_EQ(state.pending.size(), 1u);
  EXPECT_EQ(state.pending[0].front().class_id, 3);
}

TEST(TargetFinder, JoinsTheNearestGroup) {
  FinderState state;
  FinderParams params;
  params.merge_radius_m = 0.5;
  add_sighting(state, seen(1, 5, 0.9, {0.0, 0, 0}), params);
  add_sighting(state, seen(2, 5, 0.9, {0.8, 0, 0}), params);  // beyond 0.5 of the first: a new group
  add_sighting(state, seen(3, 5, 0.9, {0.45, 0, 0}), params);  // within reach of both, nearer the second
  ASSERT_EQ(state.pending.size(), 2u);
  EXPECT_EQ(state.pending[0].size(), 1u);
  EXPECT_EQ(state.pending[1].size(), 2u);
}

}  // namespace
}  // namespace mite::explore
