#pragma once
// The progress line of long work (run, sweep, train) on stderr, redrawn in place. Shown only
// when stderr is a terminal (a log file or a pipe gets nothing) and not --quiet.
#include <chrono>
#include <string>

namespace mite::scenarios {

// One line of status text, redrawn at most ten times a second.
class StatusLine {
 public:
  explicit StatusLine(bool quiet);
  ~StatusLine();
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

  bool shown() const { return enabled_; }
  // True when a redraw is allowed now (the last one was at least 100 ms ago); callers build
  // their text only then.
  bool due() const;
  void show(const std::string& text);
  // Clears the line (before ordinary output).
  void clear();
  // Wall seconds since the line was created.
  double elapsed_s() const;

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_draw_{};
  bool drawn_ = false;
};

// Counted work (the runs of a sweep): "3/12 runs, 0.50 runs/s, ETA 18 s".
class ProgressLine {
 public:
  // `unit` names what is counted ("runs"); `already_done` were finished before this session
  // and do not count toward the rate.
  ProgressLine(bool quiet, std::string unit, std::size_t total, std::size_t already_done);
  void update(std::size_t done, std::size_t failed);
  void finish() { line_.clear(); }
  bool shown() const { return line_.shown(); }

 private:
  StatusLine line_;
  std::string unit_;
  std::size_t total_, start_done_;
};

// "1 h 02 min", "3 min 20 s", "12 s".
std::string format_duration(double seconds);

// A simulation's progress: "sim 12.0/60.0 s, 23.5x real time, ETA 2 s".
std::string simulation_progress_text(double sim_now_s, double sim_end_s, double wall_elapsed_s);
// A simulated-over-wall time ratio: "25x", "2.5x", "0.42x" (a run slower than real time shows
// its factor, not "0x").
std::string realtime_factor_text(double factor);

}  // namespace mite::scenarios
