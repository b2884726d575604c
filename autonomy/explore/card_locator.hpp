#pragma once
// Where a seen card is: from the (estimated) camera pose, the card's bearing (the centre of its
// pixel box) and its apparent size (distance = fx * width_m / box width in pixels, or from the
// height). Monocular, so the size is the only depth cue; a card seen obliquely (turned about the
// vertical) looks narrower and is placed too far by its width, but keeps its height.
#include <Eigen/Geometry>

#include "autonomy/explore/coverage.hpp"

namespace mite::explore {

// Pixel columns u_min..u_max and rows v_min..v_max covered by the card, inclusive: its width in
// pixels is u_max - u_min + 1 (pixel centres at integers, so a card spanning [a, b] in continuous
// image coordinates covers about b - a pixels).
struct PixelBox { int u_min = 0, v_min = 0, u_max = 0, v_max = 0; };

struct CardFix {
  Eigen::Vector3d position_m{0, 0, 0};  // the card's centre in the world
  double distance_m = 0;                // from the camera's optical centre to position_m
  sim::OpCounts ops;
};

// Depth z = fx * card_width_m / (u_max - u_min + 1), or with card_height_m > 0
// z = fy * card_height_m / (v_max - v_min + 1) (for an upright card seen from the side: its box
// height is its nearer edge's, so z is that edge's depth, short of the centre's by at most half
// the width); the size taken as at least one pixel (an inverted box is a card at the resolution
// limit, not a negative distance); the ray through the box centre ((u_min + u_max) / 2,
// (v_min + v_max) / 2) scaled to that depth, taken to the world.
// Counting rule (either size): 15 fp32 MACs (fx * width_m or fy * height_m, the ray's 2
// scalings by depth, the 9 of the rotation, 3 for the distance) + 14 element-wise ops (box
// centre 4, size 1, depth's division 1, the ray's 2 offsets and 2 divisions, 3 translation adds,
// the square root).
CardFix locate_card(const GroundCamera&, const Eigen::Isometry3d& world_from_camera, const PixelBox&,
                    double card_width_m, double card_height_m = 0.0);

}  // namespace mite::explore
