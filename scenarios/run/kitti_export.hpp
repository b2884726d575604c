#pragma once
// `/outputs/kitti`: every camera's frames, as the robot's software saw them (noisy), and the
// camera's true poses, in the KITTI odometry layout, so the run can be replayed by mite's KITTI
// reader or any KITTI tool:
//   OUT/kitti/ROBOT/sequences/00/image_0/000000.png ...   8-bit greyscale frames
//   OUT/kitti/ROBOT/sequences/00/calib.txt                P0..P3 = K [I | 0] (monocular)
//   OUT/kitti/ROBOT/sequences/00/times.txt                simulated time of each frame (s)
//   OUT/kitti/ROBOT/poses/00.txt                          camera-to-world poses, world = first frame's camera
//   OUT/kitti/ROBOT/results/TASK/00.txt                   a VO task's estimated poses, as it produced them
//                                                         (same frames and convention: the KITTI devkit's
//                                                         and evo's input beside poses/00.txt)
// It is written into the run's staging folder (scenarios/run/output_dir.hpp), which becomes part of
// OUT only when the run succeeds.
#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

#include "autonomy/navigate/trajectory.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "sim/time.hpp"

namespace mite::scenarios {

class KittiExport {
 public:
  // Writes under `dir`/kitti.
  explicit KittiExport(const std::string& dir);

  // Registers camera `index` (its robot's name names the folder).
  void add_camera(std::size_t index, const std::string& robot, const render::PinholeIntrinsics& intrinsics);
  // One exposure of camera `index`: its frame and the body-convention camera pose of render/.
  void add_frame(std::size_t index, sim::Time t, const render::Image& frame, const Eigen::Isometry3d& world_from_camera);
  // A VO task's estimate of camera `index`'s poses (camera-to-world in the first frame's optical
  // frame, one per frame it ran on), written by finish() to results/TASK/00.txt. Returns that
  // path relative to OUT.
  std::string add_estimate(std::size_t index, const std::string& task, const navigate::Trajectory& estimate);
  // Writes calib, times, poses and estimates once the run is over.
  void finish();

 private:
  struct Sequence {
    std::string robot;
    render::PinholeIntrinsics intrinsics;
    std::vector<double> times;
    navigate::Trajectory poses;
    Eigen::Isometry3d first_world_from_optical = Eigen::Isometry3d::Identity();
    std::map<std::string, navigate::Trajectory> estimates;  // by VO task
  };
  std::string dir_;  // `dir`/kitti
  std::map<std::size_t, Sequence> sequences_;
};

}  // namespace mite::scenarios
