#include "scenarios/cli/stop_signals.hpp"

#include <signal.h>

#include <csignal>

#include "scenarios/cli/exit_codes.hpp"

namespace mite::scenarios {
namespace {

std::atomic<bool> g_interrupt{false};
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal_number) {
  g_stop_signal = signal_number;
  g_interrupt.store(true);
}
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

}  // namespace

const std::atomic<bool>& stop_requested() { return g_interrupt; }

void catch_stop_signals() {
  struct sigaction action {};
  sigemptyset(&action.sa_mask);
  action.sa_handler = on_stop_signal;
  for (int s : kStopSignals) ::sigaction(s, &action, nullptr);
}

int interrupted_exit_code() { return g_stop_signal ? 128 + g_stop_signal : kExitInterrupted; }

const char* stop_signal_name() {
  switch (g_stop_signal) {
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "SIGINT";
  }
}

}  // namespace mite::scenarios
