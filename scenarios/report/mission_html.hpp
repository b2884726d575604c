#pragma once
// report.html's mission section: the outcome table and the top-down map (arena, obstacles, the
// camera's true coverage, the true and estimated paths, cards found / missed / wrong, home, and
// where the battery rule turned the robot home), from report.json's robots[].mission.
#include <string>

#include <nlohmann/json.hpp>

namespace mite::scenarios {

// Empty when the robot has no mission.
std::string mission_section(const nlohmann::json& robot);

}  // namespace mite::scenarios
