#pragma once
// What a task's report may write (a TaskOutputs): files into the run's staging folder, KITTI
// estimates. Built by the runner for each robot when the report is made.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>

#include "scenarios/run/output_dir.hpp"
#include "scenarios/run/run_state.hpp"

namespace mite::scenarios {

class RunOutputs final : public TaskOutputs {
 public:
  RunOutputs(RunState& run, StagedOutputDir& out, std::size_t robot) : run_(run), out_(out), robot_(robot) {}
  const std::string& robot_name() const override { return run_.robots[robot_].config->name; }
  void write_file(const std::string& name, const std::string& contents) override;
  std::optional<std::pair<std::string, std::string>> kitti_estimate(const std::string& task,
                                                                    const navigate::Trajectory& estimate) override;

 private:
  RunState& run_;
  StagedOutputDir& out_;
  std::size_t robot_;
};

}  // namespace mite::scenarios
