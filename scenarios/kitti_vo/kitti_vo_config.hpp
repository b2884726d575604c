#pragma once
// `mite vo CONFIG.json`: the visual odometry of a scenario's VO task run on a KITTI odometry
// sequence from disk (or one mite exported with /outputs/kitti), with the paper's camera noise
// added to its images. The config is validated in full before anything runs; every problem
// names its JSON pointer, or the KITTI file and line (docs/TASKS.md, "mite vo").
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autonomy/navigate/kitti_io.hpp"
#include "energy/cost_model.hpp"
#include "render/noise.hpp"
#include "scenarios/config/config.hpp"

namespace mite::scenarios {

struct KittiVoConfig {
  navigate::KittiSequence sequence;  // frames, calibration, times, ground truth (may be empty)
  std::size_t first_frame = 0;
  std::size_t frames = 0;  // frames run, from first_frame
  int width = 0, height = 0;  // of the sequence's images (its first frame)
  std::uint64_t seed = 1;
  render::NoiseParams noise;
  VisualOdometryConfig visual_odometry;  // camera intrinsics from calib.txt's P0
  energy::CostModel prices;
  std::string output_dir = "out/vo";
  nlohmann::json document;  // the effective config (after --set and --seed)
  std::string sha256;       // of document.dump()
  std::string source;
};

// Reads and validates; throws InputError listing every problem.
KittiVoConfig load_kitti_vo_file(const std::string& path, const std::vector<std::string>& overrides,
                                 std::optional<std::uint64_t> seed);

}  // namespace mite::scenarios
