#include "scenarios/tasks/vo_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "autonomy/navigate/trajectory_metrics.hpp"

namespace mite::scenarios {

using nlohmann::json;

double path_length(const navigate::Trajectory& t) {
  double length = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) length += (t[i].translation() - t[i - 1].translation()).norm();
  return length;
}

std::string vo_trajectory_csv(const std::vector<double>& times_s, const navigate::Trajectory& truth,
                              const navigate::Trajectory& estimate, const Eigen::Isometry3d* world_from_first) {
  std::string csv = "frame,time_s,truth_x_m,truth_y_m,truth_z_m,estimate_x_m,estimate_y_m,estimate_z_m";
  if (world_from_first)
    csv += ",world_truth_x_m,world_truth_y_m,world_truth_z_m,world_estimate_x_m,world_estimate_y_m,world_estimate_z_m,"
           "world_aligned_estimate_x_m,world_aligned_estimate_y_m,world_aligned_estimate_z_m";
  csv += "\n";
  std::optional<navigate::Similarity> alignment;
  if (world_from_first && truth.size() >= 2 && truth.size() == estimate.size())
    alignment = navigate::absolute_trajectory_error(estimate, truth, /*with_scale=*/true).alignment;
  char line[128];
  const auto xyz = [&line](const Eigen::Vector3d& p) {
    std::snprintf(line, sizeof line, ",%.17g,%.17g,%.17g", p.x(), p.y(), p.z());
    return std::string(line);
  };
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Vector3d g = truth.empty() ? Eigen::Vector3d::Constant(NAN) : Eigen::Vector3d(truth[i].translation());
    const Eigen::Vector3d e = estimate[i].translation();
    std::snprintf(line, sizeof line, "%zu,%.9f", i, times_s[i]);
    std::string row = line;
    row += xyz(g) + xyz(e);
    if (world_from_first) {
      row += xyz(*world_from_first * g) + xyz(*world_from_first * e);
      row += alignment ? xyz(*world_from_first * alignment->apply(e)) : std::string(",,,");
    }
    csv += row + "\n";
  }
  return csv;
}

json vo_work_per_frame_json(const navigate::VoStepWork& work, std::int64_t frames) {
  const sim::OpCounts total = work.ops();
  const auto per_frame = [frames](auto v) { return static_cast<double>(v) / static_cast<double>(frames); };
  return {{"detector_macs", per_frame(work.detector.macs)},
          {"detector_comparisons", per_frame(work.detector.comparisons + work.detector.nms_comparisons)},
          {"macs_fp32", per_frame(total.macs_fp32)},
          {"elementwise_ops", per_frame(total.elementwise_ops)},
          {"comparisons", per_frame(total.comparisons)}};
}

void add_vo_accuracy_json(json& row, const navigate::Trajectory& estimate, const navigate::Trajectory& truth) {
  if (estimate.size() < 2 || truth.size() != estimate.size()) return;
  const double length = path_length(truth);
  const auto errors = navigate::position_errors(estimate, truth);
  const auto ate = navigate::absolute_trajectory_error(estimate, truth, /*with_scale=*/true);
  navigate::RelativeErrorParams rel;
  rel.lengths.clear();
  for (int k = 1; k <= 8; ++k) rel.lengths.push_back(0.1 * k * length);
  rel.step = 1;
  json relative = nullptr;
  if (length > 0.0) {
    const auto r = navigate::kitti_relative_error(estimate, truth, rel);
    relative = {{"translation_percent", r.translation_percent}, {"rotation_deg_per_m", r.rotation_deg_per_m}, {"segments", r.segments}};
  }
  row["errors"] = {{"mean_euclidean_m", errors.mean_euclidean}, {"mse_m2", errors.mse}, {"rmse_m", errors.rmse}, {"max_m", errors.max},
                   {"final_m", (estimate.back().translation() - truth.back().translation()).norm()}};
  row["ate"] = {{"rmse_m", ate.rmse}, {"mean_m", ate.mean}, {"scale", ate.alignment.scale}};
  row["relative"] = relative;
}

}  // namespace mite::scenarios
