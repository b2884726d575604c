#pragma once
// Bumps: how often a robot ran into an obstacle, from the physics' own contacts
// (sim::World::obstacle_contacts; the ground plane is not an obstacle). A bump is a physics step
// in which one of the robot's bodies touches an obstacle after a step in which none did, so a
// robot pressed against a wall counts one bump, not one per step.
#include <cstdint>
#include <vector>

#include "sim/world.hpp"

namespace mite::robots {

class BumpCounter {
 public:
  explicit BumpCounter(std::vector<sim::BodyIndex> bodies) : bodies_(std::move(bodies)) {}
  // After each physics step: reads the step's obstacle contacts.
  void after_step(const sim::World& world);
  std::int64_t bumps() const { return bumps_; }
  bool touching() const { return touching_; }  // in the last step

 private:
  std::vector<sim::BodyIndex> bodies_;
  bool touching_ = false;
  std::int64_t bumps_ = 0;
};

}  // namespace mite::robots
