#include "robots/bump_counter.hpp"

#include <algorithm>

namespace mite::robots {

void BumpCounter::after_step(const sim::World& world) {
  const std::vector<sim::ObstacleContact>& contacts = world.obstacle_contacts();
  const bool touching = std::any_of(contacts.begin(), contacts.end(), [this](const sim::ObstacleContact& c) {
    return std::find(bodies_.begin(), bodies_.end(), c.body) != bodies_.end();
  });
  if (touching && !touching_) ++bumps_;
  touching_ = touching;
}

}  // namespace mite::robots
