#pragma once
// What the cameras see, built from the scenario and the physics state: the static part
// (ground, obstacles, their seeded textures) once per run, the robots' bodies per exposure.
#include <vector>

#include "render/scene.hpp"
#include "scenarios/config/config.hpp"
#include "sim/world.hpp"

namespace mite::scenarios {

// Object ids in label images: 1 the ground, 2.. obstacles in order, then cards, then robots.
// Class ids: a card's is its label + 1 (0 means "no class"); nothing else has one.
struct SceneIds {
  std::uint32_t ground = 1;
  std::uint32_t first_obstacle = 2;
  std::uint32_t first_card = 0;   // set by build_static_scene
  std::uint32_t first_robot = 0;  // set by build_static_scene
};

struct StaticScene {
  render::Scene scene;  // ground and obstacles; robots are appended per exposure
  SceneIds ids;
};

StaticScene build_static_scene(const ScenarioConfig& config);

// The static scene plus every robot's body at its current pose, into `out` (reused), except
// the body of `viewer` (the robot whose camera looks: a camera sees out of its own body).
void compose_scene(const StaticScene& base, const ScenarioConfig& config, const sim::World& world,
                   const std::vector<sim::BodyIndex>& robot_bodies, std::size_t viewer, render::Scene& out);

}  // namespace mite::scenarios
