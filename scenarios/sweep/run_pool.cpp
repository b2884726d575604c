#include "scenarios/sweep/run_pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/select.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>

namespace mite::scenarios {
namespace {

volatile sig_atomic_t g_interrupted = 0;  // the signal that interrupted the sweep, else 0
extern "C" void on_interrupt(int signal_number) { g_interrupted = signal_number; }
extern "C" void on_child(int) {}

sigset_t g_saved_mask;
struct sigaction g_saved_int, g_saved_term, g_saved_hup, g_saved_chld;

}  // namespace

namespace {
std::string g_self_executable;  // empty: /proc/self/exe
}  // namespace

void set_self_executable(std::string path) { g_self_executable = std::move(path); }

std::string self_executable() {
  if (!g_self_executable.empty()) return g_self_executable;
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error(std::string("cannot find this program's path (/proc/self/exe): ") + std::strerror(errno));
  return std::string(buf, static_cast<std::size_t>(n));
}

ChildProcesses::ChildProcesses() {
  g_interrupted = 0;
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGHUP);
  sigaddset(&block, SIGCHLD);
  ::sigprocmask(SIG_BLOCK, &block, &g_saved_mask);
  struct sigaction sa {};
  sigemptyset(&sa.sa_mask);
  sa.sa_handler = on_interrupt;  // no SA_RESTART: the wait must return
  ::sigaction(SIGINT, &sa, &g_saved_int);
  ::sigaction(SIGTERM, &sa, &g_saved_term);
  ::sigaction(SIGHUP, &sa, &g_saved_hup);
  sa.sa_handler = on_child;
  sa.sa_flags = SA_NOCLDSTOP;
  ::sigaction(SIGCHLD, &sa, &g_saved_chld);
}

ChildProcesses::~ChildProcesses() {
  // A sweep that ends by an exception still takes its children down with it.
  for (const auto& [pid, tag] : children_) ::kill(pid, SIGKILL);
  for (const auto& [pid, tag] : children_) ::waitpid(pid, nullptr, 0);
  ::sigaction(SIGINT, &g_saved_int, nullptr);
  ::sigaction(SIGTERM, &g_saved_term, nullptr);
  ::sigaction(SIGHUP, &g_saved_hup, nullptr);
  ::sigaction(SIGCHLD, &g_saved_chld, nullptr);
  ::sigprocmask(SIG_SETMASK, &g_saved_mask, nullptr);
}

void ChildProcesses::start(std::size_t tag, const std::vector<std::string>& argv, const std::string& log_path) {
  // Everything the child needs is prepared before fork.
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start a run: fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGHUP, SIG_DFL);
    ::signal(SIGCHLD, SIG_DFL);
    ::sigprocmask(SIG_SETMASK, &g_saved_mask, nullptr);
    // The run's folder was made afresh for it: the log is created new, never through a link.
    const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (log < 0 || in < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(log, 1);
    ::dup2(log, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  children_[pid] = tag;
}

std::optional<FinishedChild> ChildProcesses::reap() {
  int status = 0;
  const pid_t pid = ::waitpid(-1, &status, WNOHANG);
  if (pid <= 0) return std::nullopt;
  const auto it = children_.find(pid);
  if (it == children_.end()) return std::nullopt;
  FinishedChild done{it->second, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)};
  children_.erase(it);
  return done;
}

std::optional<FinishedChild> ChildProcesses::wait_any(int timeout_ms) {
  for (;;) {
    if (auto done = reap()) return done;
    if (g_interrupted || (children_.empty() && timeout_ms < 0)) return std::nullopt;
    // Signals are blocked outside this call; pselect unblocks them atomically, so a SIGCHLD or
    // SIGINT that arrived after the checks above still wakes it.
    sigset_t wait_mask = g_saved_mask;
    sigdelset(&wait_mask, SIGINT);
    sigdelset(&wait_mask, SIGTERM);
    sigdelset(&wait_mask, SIGHUP);
    sigdelset(&wait_mask, SIGCHLD);
    if (timeout_ms < 0) {
      ::sigsuspend(&wait_mask);
      continue;
    }
    const timespec timeout{timeout_ms / 1000, (timeout_ms % 1000) * 1000000L};
    if (::pselect(0, nullptr, nullptr, nullptr, &timeout, &wait_mask) == 0) return reap();
  }
}

std::optional<FinishedChild> ChildProcesses::wait_any_uninterruptible() {
  for (;;) {
    if (auto done = reap()) return done;
    if (children_.empty()) return std::nullopt;
    sigset_t wait_mask = g_saved_mask;
    sigdelset(&wait_mask, SIGCHLD);
    ::sigsuspend(&wait_mask);
  }
}

bool ChildProcesses::interrupted() const { return g_interrupted != 0; }
int ChildProcesses::interrupt_signal() const { return g_interrupted; }

void ChildProcesses::interrupt_all() {
  for (const auto& [pid, tag] : children_) ::kill(pid, SIGINT);
}

}  // namespace mite::scenarios
