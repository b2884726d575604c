#pragma once
// Scenario keys of what cameras see and how: surface appearances and robot cameras.
#include "robots/devices.hpp"
#include "scenarios/config/config.hpp"
#include "scenarios/config/input_files.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

// `files` resolves a texture_file (against the scenario file's folder) and records it.
// The PNG named at `key`: read bounded and recorded by `files`, its header checked before it is
// decoded. Throws sim::BadInputFile ("image file ...").
std::shared_ptr<const render::Image> read_image_input(InputFiles& files, const std::string& key, const std::string& file);

AppearanceConfig read_appearance(ObjectReader appearance, const AppearanceConfig& fallback, InputFiles& files,
                                 Problems& problems);
// `mount_fallback` is the robot kind's default camera position (robots/devices.hpp).
// A camera's /noise object (render::NoiseParams; the keys are its field names).
render::NoiseParams read_noise(ObjectReader noise, Problems& problems);
std::optional<CameraSetup> read_camera(ObjectReader camera, const robots::CameraMount& mount_fallback, Problems& problems);

}  // namespace mite::scenarios
