#pragma once
// What a run writes of each exposure: the first /outputs/frames of every camera as PNG in
// frames/ROBOT/, and with /outputs/kitti every frame in the KITTI layout (run/kitti_export.hpp).
#include "scenarios/run/run_state.hpp"

namespace mite::scenarios {

// `robot`'s latest exposure (robot.frame, taken at robot.frame_pose), numbered robot.exposures.
void write_frame_outputs(RunState& run, const RobotRun& robot);

}  // namespace mite::scenarios
