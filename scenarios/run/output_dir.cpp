#include "scenarios/run/output_dir.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "scenarios/config/load.hpp"

namespace mite::scenarios {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kStagingPrefix = ".mite-run.";
constexpr std::string_view kAsidePrefix = ".mite-old.";

std::string own_name(std::string_view prefix) { return std::string(prefix) + std::to_string(::getpid()); }

// A PID as mite writes it: decimal, no sign or leading zero, at most 9 digits (Linux's pid_max
// is at most 2^22); 0 is refused, since kill(0, ...) would address the whole process group.
std::optional<long> pid_of(std::string_view digits) {
  if (digits.empty() || digits.size() > 9 || digits[0] == '0') return std::nullopt;
  for (char c : digits)
    if (c < '0' || c > '9') return std::nullopt;
  long pid = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return pid;
}

std::string command_name(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}

// Whether `pid` is another process running this same program (a mite writing into the folder).
bool running_mite(long pid) {
  if (pid == ::getpid()) return false;
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  const std::string name = command_name(std::to_string(pid));
  return !name.empty() && name == command_name("self");
}

void rename_or_throw(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw std::runtime_error("cannot move " + from.string() + " to " + to.string() + ": " + ec.message());
}

std::vector<fs::path> entries_of(const fs::path& dir) {
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir)) entries.push_back(e.path());
  return entries;
}

}  // namespace

bool run_output_name(const std::string& name) {
  static const std::array<std::string_view, 5> fixed = {"report.json", "report.html", "trace.jsonl", "frames", "kitti"};
  for (std::string_view f : fixed)
    if (name == f) return true;
  const auto csv_named = [&](std::string_view prefix) {
    return name.size() > prefix.size() + 4 && name.starts_with(prefix) && name.ends_with(".csv");
  };
  return csv_named("energy_") || csv_named("trajectory_");
}

std::optional<long> temp_name_pid(const std::string& name) {
  for (std::string_view prefix : {kStagingPrefix, kAsidePrefix})
    if (name.starts_with(prefix)) return pid_of(std::string_view(name).substr(prefix.size()));
  // ".NAME.tmp<PID>", NAME not empty.
  const std::size_t tmp = name.rfind(".tmp");
  if (name.empty() || name[0] != '.' || tmp == std::string::npos || tmp < 2) return std::nullopt;
  return pid_of(std::string_view(name).substr(tmp + 4));
}

void remove_dead_runs_debris(const std::string& dir) {
  std::vector<fs::path> debris;
  for (const fs::path& p : entries_of(dir)) {
    const std::string name = p.filename().string();
    const auto pid = temp_name_pid(name);
    if (!pid) continue;
    // mite writes regular files and its staging folder, never links: a link at one of its names
    // is not a running mite's, whatever process has that PID now (links planted at the next
    // PIDs can name a mite running elsewhere). It is removed, never followed.
    std::error_code ec;
    const bool link = fs::is_symlink(fs::symlink_status(p, ec));
    if (!link && running_mite(*pid))
      throw InputError({"output folder " + dir + ": mite process " + std::to_string(*pid) + " is writing into it (" + name +
                        "); wait for it to finish or choose another folder"});
    debris.push_back(p);
  }
  std::error_code ec;
  for (const fs::path& p : debris) fs::remove_all(p, ec);  // a link is removed, never followed
}

StagedOutputDir::StagedOutputDir(std::string out_dir) : out_(std::move(out_dir)) {
  std::error_code ec;
  created_out_ = !fs::exists(fs::symlink_status(out_, ec));
  fs::create_directories(out_, ec);
  if (ec) throw std::runtime_error("cannot create output directory " + out_ + ": " + ec.message());
  try {
    remove_dead_runs_debris(out_);
    staging_ = (fs::path(out_) / own_name(kStagingPrefix)).string();
    if (::mkdir(staging_.c_str(), 0700) != 0)
      throw std::runtime_error("cannot create " + staging_ + ": " + std::strerror(errno));
  } catch (...) {
    if (created_out_) fs::remove(out_, ec);
    throw;
  }
}

StagedOutputDir::~StagedOutputDir() { discard(); }

std::string StagedOutputDir::staged(const std::string& name) const { return (fs::path(staging_) / name).string(); }

void StagedOutputDir::commit() {
  const fs::path out(out_), staging(staging_), aside = out / own_name(kAsidePrefix);
  if (::mkdir(aside.c_str(), 0700) != 0) throw std::runtime_error("cannot create " + aside.string() + ": " + std::strerror(errno));
  // The earlier run's files go aside first; its report.json stays until the new one replaces
  // it, so at every moment the folder names the scenario whose files it holds.
  for (const fs::path& p : entries_of(out)) {
    const std::string name = p.filename().string();
    if (name != "report.json" && run_output_name(name)) rename_or_throw(p, aside / name);
  }
  for (const fs::path& p : entries_of(staging))
    if (p.filename() != "report.json") rename_or_throw(p, out / p.filename());
  if (fs::exists(staging / "report.json")) rename_or_throw(staging / "report.json", out / "report.json");
  finished_ = true;
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::remove_all(aside, ec);
}

void StagedOutputDir::discard() {
  if (finished_) return;
  finished_ = true;
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  if (created_out_) fs::remove(out_, ec);  // only if still empty
}

}  // namespace mite::scenarios
