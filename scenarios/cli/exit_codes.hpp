#pragma once
// The exit codes of every `mite` command: 0 ok, 1 anything else, 2 bad input, 3 simulation
// failure, 4 results differ from the expected ones (--expect-hash, --expect-results), 130
// interrupted (128 + the signal's number when a signal stopped it).

namespace mite::scenarios {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSimulationFailure = 3;
// The run or sweep finished and wrote everything, but its results are not the ones expected.
inline constexpr int kExitResultsDiffer = 4;
inline constexpr int kExitInterrupted = 130;

}  // namespace mite::scenarios
