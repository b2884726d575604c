#include "autonomy/explore/card_locator.hpp"

#include <algorithm>

namespace mite::explore {

CardFix locate_card(const GroundCamera& camera, const Eigen::Isometry3d& world_from_camera, const PixelBox& box,
                    double card_width_m, double card_height_m) {
  CardFix fix;
  const double u = 0.5 * (box.u_min + box.u_max), v = 0.5 * (box.v_min + box.v_max);
  // A box narrower than one pixel (or inverted) is a card at the resolution limit: one pixel.
  const double depth = card_height_m > 0.0 ? camera.fy * card_height_m / std::max(1, box.v_max - box.v_min + 1)
                                           : camera.fx * card_width_m / std::max(1, box.u_max - box.u_min + 1);
  const Eigen::Vector3d in_camera{depth * ((u - camera.cx) / camera.fx), depth * ((v - camera.cy) / camera.fy), depth};
  fix.position_m = world_from_camera * in_camera;
  fix.distance_m = in_camera.norm();
  fix.ops.macs_fp32 = 1 + 2 + 9 + 3;
  fix.ops.elementwise_ops = 4 + 1 + 1 + 4 + 3 + 1;
  return fix;
}

}  // namespace mite::explore
