#include "scenarios/run/kitti_export.hpp"

#include <cstdio>
#include <filesystem>

#include "autonomy/navigate/kitti_io.hpp"

namespace mite::scenarios {

namespace fs = std::filesystem;

KittiExport::KittiExport(const std::string& dir) : dir_((fs::path(dir) / "kitti").string()) {}

void KittiExport::add_camera(std::size_t index, const std::string& robot, const render::PinholeIntrinsics& intrinsics) {
  Sequence s;
  s.robot = robot;
  s.intrinsics = intrinsics;
  const auto paths = navigate::kitti_paths(fs::path(dir_) / robot, 0);
  fs::create_directories(paths.sequence_directory / "image_0");
  fs::create_directories(paths.poses_file.parent_path());
  sequences_[index] = std::move(s);
}

void KittiExport::add_frame(std::size_t index, sim::Time t, const render::Image& frame, const Eigen::Isometry3d& world_from_camera) {
  Sequence& s = sequences_.at(index);
  const Eigen::Isometry3d world_from_optical = world_from_camera * Eigen::Isometry3d(render::body_from_optical());
  if (s.poses.empty()) s.first_world_from_optical = world_from_optical;
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.png", s.poses.size());
  render::write_png(navigate::kitti_paths(fs::path(dir_) / s.robot, 0).sequence_directory / "image_0" / name, frame);
  s.poses.push_back(s.first_world_from_optical.inverse() * world_from_optical);
  s.times.push_back(sim::to_seconds(t));
}

std::string KittiExport::add_estimate(std::size_t index, const std::string& task, const navigate::Trajectory& estimate) {
  Sequence& s = sequences_.at(index);
  s.estimates[task] = estimate;
  return (fs::path("kitti") / s.robot / "results" / task / "00.txt").string();
}

void KittiExport::finish() {
  for (const auto& [index, s] : sequences_) {
    const auto paths = navigate::kitti_paths(fs::path(dir_) / s.robot, 0);
    const auto& in = s.intrinsics;
    navigate::write_kitti_calibration(paths.sequence_directory / "calib.txt",
                                      navigate::monocular_calibration(navigate::PinholeIntrinsics{in.fx, in.fy, in.cx, in.cy}));
    navigate::write_kitti_times(paths.sequence_directory / "times.txt", s.times);
    navigate::write_kitti_poses(paths.poses_file, s.poses);
    for (const auto& [task, estimate] : s.estimates) {
      const fs::path file = fs::path(dir_) / s.robot / "results" / task / "00.txt";
      fs::create_directories(file.parent_path());
      navigate::write_kitti_poses(file, estimate);
    }
  }
}

}  // namespace mite::scenarios
