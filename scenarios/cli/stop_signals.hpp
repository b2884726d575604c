#pragma once
// SIGINT, SIGTERM and SIGHUP stop `mite run` and `mite train` between events (or batches):
// nothing is written, and the exit code is 128 + the signal's number, as if the signal had
// ended the process (docs/RELIABILITY.md "Interruption").
#include <atomic>

namespace mite::scenarios {

// Set once a stop signal arrived (after catch_stop_signals); the work polls it.
const std::atomic<bool>& stop_requested();
void catch_stop_signals();
// The exit code and the message's tail for work that stopped on a signal.
int interrupted_exit_code();
const char* stop_signal_name();

}  // namespace mite::scenarios
