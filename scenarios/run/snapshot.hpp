#pragma once
// `mite render`: physics (and everything else) runs up to the requested time, then one frame of
// the chosen camera is rendered, with and without noise, and the run ends.
#include "scenarios/run/run_state.hpp"
#include "scenarios/run/runner.hpp"

namespace mite::scenarios {

// `run` holds the built world (runner.cpp's build_world with the scene). Throws InputError for
// a robot without a camera, SimulationFailure when physics diverges before the time.
RunResult take_snapshot(RunState& run, const SnapshotRequest& request);

}  // namespace mite::scenarios
