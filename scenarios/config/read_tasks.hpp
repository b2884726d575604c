#pragma once
// Scenario keys of a robot's tasks (/robots/N/tasks): what every task has (kind, name,
// placement and its adaptive rule; period_s and phase_s for periodic kinds), then the kind's own
// keys, read by its file in tasks/ (tasks/task.hpp).
#include <optional>
#include <vector>

#include "scenarios/config/config.hpp"
#include "scenarios/config/input_files.hpp"
#include "scenarios/config/json_reader.hpp"
#include "scenarios/config/read_cards.hpp"

namespace mite::scenarios {

// `camera` is the robot's camera, if any (frame-driven tasks need one); `files` resolves
// relative file names (SLIPD masks, classifier weights).
// `loaded`: the classifier weights the scenario has read so far (read_cards.hpp); `scenario`: the
// scenario read so far (its world).
std::vector<TaskConfig> read_tasks(ArrayReader tasks, const std::optional<CameraSetup>& camera, InputFiles& files,
                                   LoadedClassifiers& loaded, const ScenarioConfig& scenario, Problems& problems);
// Each task's kind checks it against the rest of its robot (TaskKind::link); `robot_path` is
// the robot's JSON pointer.
void link_tasks(RobotConfig& robot, const std::string& robot_path, Problems& problems);
// The keys of a `visual_odometry` task (in the task object `task`); `mite vo` reads them too.
VisualOdometryConfig read_visual_odometry(ObjectReader& task, const std::optional<CameraSetup>& camera,
                                          InputFiles& files, Problems& problems);

}  // namespace mite::scenarios
