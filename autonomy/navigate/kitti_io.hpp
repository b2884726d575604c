#pragma once
// The KITTI odometry format, so the pipeline runs on the real dataset and any mite run can be
// exported for other tools:
//   <root>/sequences/NN/image_0/000000.png ...   8-bit greyscale frames, numbered from 0
//   <root>/sequences/NN/calib.txt                "P0: p00 p01 ... p23" (3 x 4 row-major), P1.., Tr
//   <root>/sequences/NN/times.txt                one timestamp (s) per frame (optional)
//   <root>/poses/NN.txt                          one camera-to-world pose per line, 3 x 4 row-major
// Every parse error names the file and, where there is one, the line.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "autonomy/navigate/pinhole_camera.hpp"
#include "autonomy/navigate/trajectory.hpp"

namespace mite::navigate {

// The largest KITTI text file read (poses, calibration, times): a 4541-frame sequence's poses
// are about 1 MB.
inline constexpr std::uint64_t kMaxKittiTextBytes = 64ull << 20;

using ProjectionMatrix = Eigen::Matrix<double, 3, 4>;

struct KittiCalibration {
  std::map<std::string, ProjectionMatrix> entries;  // "P0", "P1", ..., "Tr"; P0 is required

  const ProjectionMatrix& p0() const;
  PinholeIntrinsics camera0() const;  // fx, fy, cx, cy of P0
};

KittiCalibration read_kitti_calibration(const std::filesystem::path& path);
void write_kitti_calibration(const std::filesystem::path& path, const KittiCalibration& calibration);

Trajectory read_kitti_poses(const std::filesystem::path& path);
// times.txt: one timestamp (s) a line, written with 17 significant digits.
void write_kitti_times(const std::filesystem::path& path, const std::vector<double>& times);
void write_kitti_poses(const std::filesystem::path& path, const Trajectory& poses);

struct KittiSequence {
  std::filesystem::path directory;                // .../sequences/NN
  std::vector<std::filesystem::path> image_files; // image_0/000000.png, 000001.png, ...
  KittiCalibration calibration;
  Trajectory poses;          // empty when no pose file was given (KITTI's test sequences)
  std::vector<double> times; // empty when times.txt is absent
};

// The paths of sequence `id` under a dataset root: {root/sequences/NN, root/poses/NN.txt}.
struct KittiPaths {
  std::filesystem::path sequence_directory;
  std::filesystem::path poses_file;
};
KittiPaths kitti_paths(const std::filesystem::path& root, int sequence_id);

// Reads the frame list, calibration, times and (when poses_file is non-empty) poses, checking
// that frames are numbered 000000.. without gaps and that there is one pose per frame.
KittiSequence read_kitti_sequence(const std::filesystem::path& sequence_directory,
                                  const std::filesystem::path& poses_file);
KittiSequence read_kitti_sequence(const std::filesystem::path& root, int sequence_id);

// Frame i as an 8-bit greyscale image.
cv::Mat load_kitti_image(const KittiSequence& sequence, std::size_t index);

// Writes sequence `id` under `root` in the layout above; times are i * frame_interval_s.
// Images must be 8-bit single-channel; poses may be empty (no pose file written) or one per image.
void write_kitti_sequence(const std::filesystem::path& root, int sequence_id, const std::vector<cv::Mat>& images,
                          const KittiCalibration& calibration, const Trajectory& poses, double frame_interval_s = 0.1);

// A calibration whose P0..P3 are all K [I | 0] for the given intrinsics (a monocular rig).
KittiCalibration monocular_calibration(const PinholeIntrinsics& camera);

}  // namespace mite::navigate
