#pragma once
// One camera exposure as the runner schedules it: render the scene, add this camera's noise,
// hash the frame for the trace, and count the pixels read for the energy ledger.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>

#include "render/noise.hpp"
#include "render/renderer.hpp"
#include "sim/random.hpp"

namespace mite::render {

struct CameraConfig {
  CameraParams camera;
  NoiseParams noise;

  sim::Problems validate() const;  // prefixed "camera/" and "noise/"
};

// Per-camera state carried between exposures.
struct CameraState {
  NoiseState noise;
  sim::RandomStream noise_stream;
};

// The state for a camera whose random streams are named "<stream_prefix>/noise" and
// "<stream_prefix>/fixed_pattern" under `seed` (e.g. prefix "robot/0/camera"). Throws
// std::invalid_argument naming the field if `config` is invalid.
CameraState start_camera(const CameraConfig& config, std::uint64_t seed,
                         std::string_view stream_prefix);

struct Exposure {
  ExposureCounts counts;
  std::uint64_t frame_hash = 0;  // of the noisy frame
};

// Renders `scene` into `frame` (grey), keeps a noise-free copy in `clean` when given, then adds
// one frame of noise to `frame`.
Exposure expose(const Scene& scene, const CameraConfig& config, CameraState& state,
                const Eigen::Isometry3d& world_from_camera, Image& frame, Image* clean = nullptr);

}  // namespace mite::render
