#pragma once
// What the camera has covered: the cells of the ground its image footprint reaches from a camera
// pose (the robot's estimated one in a mission, so the map lives in the estimated frame).
#include <Eigen/Geometry>

#include "autonomy/explore/grid_map.hpp"

namespace mite::explore {

// Pinhole intrinsics in pixels, OpenCV convention (pixel centres at integers: cx = (width-1)/2
// for a centred axis, as render/camera.hpp), and how far the camera is trusted to see the ground.
struct GroundCamera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double max_range_m = 2.0;
};

// world_from_camera: camera optical frame (x right, y down, z forward) to world (z up, ground z = 0).
// A cell is seen when its centre (on the ground, z = 0) is in front of the camera (depth > 0),
// within max_range_m of the optical centre, projects inside the image (u in [-0.5, width - 0.5),
// v likewise), and no blocked cell lies on the ground segment from the camera's foot to it
// (blocked cells are opaque: their height is unknown, so assume they hide what is behind), the
// camera's own cell excepted.
// Seen cells that were unknown become free; blocked cells are neither seen nor changed.
// Counting rule: per cell of the box around the camera's foot (half side max_range_m), 1
// comparison (already seen or blocked cells are skipped); per cell tested, 6 fp32 MACs (rotating
// the ground point: z = 0 saves a column) + 3 (the squared range) + 3 element-wise ops (the
// translation) + 2 comparisons (depth, range); per cell in range in front, 2 MACs + 2 element-wise
// (the projection's scalings and divisions) + 4 comparisons (image bounds); per cell passed on the
// occlusion walk, 1 comparison + 1 element-wise op (the step).
sim::OpCounts mark_seen(GridMap&, const Eigen::Isometry3d& world_from_camera, const GroundCamera&);

}  // namespace mite::explore
