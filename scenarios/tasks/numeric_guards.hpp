#pragma once
// Guards at the source of a number the report is built from (docs/RELIABILITY.md, "Numeric
// guards"). A visual-odometry pose or a network output that is NaN or infinite means the run
// failed: the runner stops at once with a message naming the robot, the task and the simulated
// time (exit code 3, no report), as it does for physics divergence, instead of carrying the
// number into trajectories, errors and report.json.
#include <string>

#include "autonomy/classify/frame_classifier.hpp"
#include "autonomy/navigate/trajectory.hpp"
#include "sim/time.hpp"

namespace mite::scenarios {

// Throws SimulationFailure if any entry of the pose's 4x4 matrix is not finite.
void check_vo_pose(const navigate::Pose& pose, const std::string& robot, const std::string& task, sim::Time at);

// Throws SimulationFailure if a logit or a probability of `answer` is not finite.
void check_classifier_output(const classify::FrameClassification& answer, const std::string& robot, const std::string& task,
                             sim::Time at);

}  // namespace mite::scenarios
