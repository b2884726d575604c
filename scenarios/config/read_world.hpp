#pragma once
// Scenario keys of the world the robots are in: /physics (step, gravity, solver) and /world
// (the ground, obstacles and their appearance, classification cards), and the geometry keys a
// plain body robot shares with obstacles (shape, surface, pose).
#include "scenarios/config/config.hpp"
#include "scenarios/config/input_files.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

// /physics and /world of `root` into `config` (its seed is already read).
void read_world(ObjectReader& root, ScenarioConfig& config, InputFiles& files, Problems& problems);

sim::Shape read_shape(ObjectReader shape);
sim::Surface read_surface(ObjectReader surface, const sim::Surface& fallback);
// position_m and rpy_deg of object `o`.
sim::Pose read_pose(ObjectReader& o);

}  // namespace mite::scenarios
