#pragma once
// Scenario keys of what cameras see and how: surface appearances and robot cameras.
#include "robots/devices.hpp"
#include "scenarios/config.hpp"
#include "scenarios/json_reader.hpp"

namespace mite::scenarios {

// `base_dir` resolves a relative texture_file (the scenario file's folder).
AppearanceConfig read_appearance(ObjectReader appearance, const AppearanceConfig& fallback, const std::string& base_dir,
                                 Problems& problems);
// `mount_fallback` is the robot kind's default camera position (robots/devices.hpp).
// A camera's /noise object (render::NoiseParams; the keys are its field names).
render::NoiseParams read_noise(ObjectReader noise, Problems& problems);
std::optional<CameraSetup> read_camera(ObjectReader camera, const robots::CameraMount& mount_fallback, Problems& problems);

}  // namespace mite::scenarios
