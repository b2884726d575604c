#pragma once
// A run's output folder holds that run's files only (docs/RELIABILITY.md "Output folders").
// The run writes everything into a staging folder inside it, OUT/.mite-run.<PID>, made new for
// it (mode 0700, so nothing can be planted in it); only when the run succeeded is it swapped
// in: the files an earlier run left in OUT (run_output_name) are moved aside into
// OUT/.mite-old.<PID>, the staged ones moved in, report.json last (it replaces the earlier
// one in one rename), and what was moved aside is removed. Other files in OUT (only possible
// with `mite run --force`) are left alone. A run that fails or is interrupted removes its
// staging folder and leaves OUT as it was.
//
// mite's own temporary names are ".NAME.tmp<PID>" (sim/output_file.hpp), ".mite-run.<PID>" and
// ".mite-old.<PID>". Those whose process is gone, left by a run that was killed (SIGKILL, a
// crash, a power cut), are removed when the next run into the folder starts; one whose process
// is a running mite makes that next run stop with the PID named.
#include <optional>
#include <string>

namespace mite::scenarios {

// Whether `name` is a file or folder that a run writes into its output folder: report.json,
// report.html, trace.jsonl, energy_*.csv, trajectory_*.csv, frames, kitti.
bool run_output_name(const std::string& name);

// The PID in `name` if it is exactly one of mite's temporary names above, else nothing.
std::optional<long> temp_name_pid(const std::string& name);

// Removes from `dir` the entries with mite's temporary names whose process is no longer a
// running mite (this process's own PID counts as gone: nothing of this run is there yet), and
// every link at such a name (mite never makes links).
// Throws InputError naming the folder and the PID when a running mite is writing into it.
void remove_dead_runs_debris(const std::string& dir);

class StagedOutputDir {
 public:
  // Creates `out_dir` (and its parents) if needed, removes dead runs' debris from it and makes
  // the staging folder. Throws std::runtime_error if it cannot.
  explicit StagedOutputDir(std::string out_dir);
  ~StagedOutputDir();  // discard() unless committed
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  // Where `name` goes while the run lasts: inside the staging folder.
  std::string staged(const std::string& name) const;
  const std::string& staging() const { return staging_; }
  // Swaps the staged files in (see above). Throws std::runtime_error if a rename fails.
  void commit();
  // Removes the staging folder, and the output folder too if this run created it (and it is
  // still empty).
  void discard();

 private:
  std::string out_;
  std::string staging_;
  bool created_out_ = false;
  bool finished_ = false;
};

}  // namespace mite::scenarios
