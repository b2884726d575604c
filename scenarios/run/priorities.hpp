#pragma once
// Priorities of events that share a time: physics first, then what reads its result.

namespace mite::scenarios {

inline constexpr int kPriorityPhysics = 0;  // a physics step; a battery's depletion
inline constexpr int kPriorityCamera = 3;   // an exposure, and the frame tasks it runs
inline constexpr int kPrioritySnapshot = 4;
inline constexpr int kPriorityTask = 5;  // periodic tasks
inline constexpr int kPriorityStateSample = 10;
inline constexpr int kPriorityEnergySample = 11;

}  // namespace mite::scenarios
