#include "scenarios/cli/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace mite::scenarios {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char buf[48];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lld s", s);
  return buf;
}

std::string realtime_factor_text(double factor) {
  char buf[32];
  std::snprintf(buf, sizeof buf, factor >= 10.0 ? "%.0fx" : factor >= 1.0 || factor == 0.0 ? "%.1fx" : "%.2gx", factor);
  return buf;
}

std::string simulation_progress_text(double sim_now_s, double sim_end_s, double wall_elapsed_s) {
  const double rate = wall_elapsed_s > 0 ? sim_now_s / wall_elapsed_s : 0.0;
  const double eta = rate > 0 ? (sim_end_s - sim_now_s) / rate : NAN;
  char buf[160];
  std::snprintf(buf, sizeof buf, "sim %.1f/%.1f s, %s real time, ETA %s", sim_now_s, sim_end_s, realtime_factor_text(rate).c_str(),
                sim_now_s > 0 ? format_duration(eta).c_str() : "?");
  return buf;
}

StatusLine::StatusLine(bool quiet)
    : enabled_(!quiet && ::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

StatusLine::~StatusLine() { clear(); }

bool StatusLine::due() const {
  return enabled_ && (!drawn_ || std::chrono::steady_clock::now() - last_draw_ >= std::chrono::milliseconds(100));
}

void StatusLine::show(const std::string& text) {
  if (!enabled_) return;
  last_draw_ = std::chrono::steady_clock::now();
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void StatusLine::clear() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

double StatusLine::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

ProgressLine::ProgressLine(bool quiet, std::string unit, std::size_t total, std::size_t already_done)
    : line_(quiet), unit_(std::move(unit)), total_(total), start_done_(already_done) {}

void ProgressLine::update(std::size_t done, std::size_t failed) {
  // Always draw the last update, however soon after the one before.
  if (!line_.shown() || (!line_.due() && done < total_)) return;
  const double elapsed = line_.elapsed_s();
  const double rate = elapsed > 0 ? static_cast<double>(done - start_done_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : NAN;
  char failures[48] = "";
  if (failed) std::snprintf(failures, sizeof failures, " (%zu failed)", failed);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu/%zu %s%s, %.2f %s/s, ETA %s", done, total_, unit_.c_str(), failures, rate,
                unit_.c_str(), done - start_done_ > 0 ? format_duration(eta).c_str() : "?");
  line_.show(buf);
}

}  // namespace mite::scenarios
