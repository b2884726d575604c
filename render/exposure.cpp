#include "render/exposure.hpp"

namespace mite::render {

sim::Problems CameraConfig::validate() const {
  sim::Problems problems;
  sim::append_nested(problems, "camera", camera.validate());
  sim::append_nested(problems, "noise", noise.validate());
  return problems;
}

CameraState start_camera(const CameraConfig& config, std::uint64_t seed,
                         std::string_view stream_prefix) {
  sim::throw_if_any(config.validate(), "camera config");
  const std::string prefix(stream_prefix);
  sim::RandomStream pattern_stream(seed, prefix + "/fixed_pattern");
  return CameraState{start_noise(config.camera.intrinsics.width, config.camera.intrinsics.height,
                                 config.noise, pattern_stream),
                     sim::RandomStream(seed, prefix + "/noise")};
}

Exposure expose(const Scene& scene, const CameraConfig& config, CameraState& state,
                const Eigen::Isometry3d& world_from_camera, Image& frame, Image* clean) {
  Exposure exposure;
  exposure.counts = render_image(scene, config.camera, world_from_camera, PixelFormat::grey8, frame);
  if (clean != nullptr) *clean = frame;
  apply_noise(frame, config.noise, state.noise, state.noise_stream);
  exposure.frame_hash = frame_hash(frame);
  return exposure;
}

}  // namespace mite::render
