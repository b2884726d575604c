#include "scenarios/run/run_outputs.hpp"

#include <filesystem>

#include "scenarios/run/output_files.hpp"

namespace mite::scenarios {

void RunOutputs::write_file(const std::string& name, const std::string& contents) { write_file_atomic(out_.staged(name), contents); }

std::optional<std::pair<std::string, std::string>> RunOutputs::kitti_estimate(const std::string& task,
                                                                              const navigate::Trajectory& estimate) {
  if (!run_.kitti) return std::nullopt;
  return std::pair{run_.kitti->add_estimate(robot_, task, estimate),
                   (std::filesystem::path("kitti") / robot_name() / "poses" / "00.txt").string()};
}

}  // namespace mite::scenarios
