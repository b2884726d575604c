#pragma once
// The worker processes of a sweep. Each run is a separate `mite run` process (the binary
// re-executes itself): ODE's random state and the OSMesa context are process-wide, so runs in
// threads of one process would race. A child dies with its parent (PR_SET_PDEATHSIG), so a
// killed sweep leaves no orphan writing into a folder that --resume is about to reuse.
#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mite::scenarios {

struct FinishedChild {
  std::size_t tag = 0;  // what the caller passed to start()
  int exit_code = 0;    // the child's exit status, or 128 + signal if a signal ended it
};

class ChildProcesses {
 public:
  // Installs SIGINT/SIGTERM/SIGHUP (set the interrupt flag) and SIGCHLD handlers for this object's
  // lifetime, with those signals blocked except while waiting, so none is missed.
  ChildProcesses();
  ~ChildProcesses();
  ChildProcesses(const ChildProcesses&) = delete;
  ChildProcesses& operator=(const ChildProcesses&) = delete;

  // Starts `argv` (argv[0] is the program) with stdin from /dev/null and stdout and stderr
  // into `log_path`. Throws std::runtime_error if it cannot fork.
  void start(std::size_t tag, const std::vector<std::string>& argv, const std::string& log_path);
  std::size_t running() const { return children_.size(); }

  // Waits until a child ends (returns it), an interrupt arrives or `timeout_ms` passes (>= 0;
  // returns nothing).
  std::optional<FinishedChild> wait_any(int timeout_ms = -1);
  // Waits for a child, ignoring interrupts (after interrupt_all, to collect every child).
  std::optional<FinishedChild> wait_any_uninterruptible();
  bool interrupted() const;
  int interrupt_signal() const;  // the signal that interrupted, 0 if none
  // Forwards SIGINT to every running child (each then exits with 130, writing nothing).
  void interrupt_all();

 private:
  std::optional<FinishedChild> reap();
  std::map<int, std::size_t> children_;  // pid -> tag
};

// This binary, for re-executing itself (/proc/self/exe), or the program set_self_executable
// named: the Python module's process is python, so it names the mite binary its sweeps run.
std::string self_executable();
void set_self_executable(std::string path);

}  // namespace mite::scenarios
