#include "scenarios/kitti_vo/kitti_vo_run.hpp"

#include <stdexcept>

#include "render/image.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/tasks/numeric_guards.hpp"

namespace mite::scenarios {

KittiVoResult run_kitti_vo(const KittiVoConfig& config, const std::function<void(std::size_t, std::size_t)>& on_frame) {
  const navigate::KittiSequence& seq = config.sequence;
  const navigate::VoParams& params = config.visual_odometry.params;
  sim::RandomStream pattern_stream(config.seed, "kitti/camera/fixed_pattern");
  sim::RandomStream noise_stream(config.seed, "kitti/camera/noise");
  render::NoiseState noise = render::start_noise(config.width, config.height, config.noise, pattern_stream);
  navigate::VoState state = navigate::initial_vo_state(params);
  const bool scored = !seq.poses.empty();
  const navigate::Pose first_inverse = scored ? seq.poses[config.first_frame].inverse() : navigate::Pose::Identity();

  KittiVoResult r;
  render::Image frame;
  for (std::size_t k = 0; k < config.frames; ++k) {
    const std::size_t index = config.first_frame + k;
    const cv::Mat image = navigate::load_kitti_image(seq, index);
    if (image.cols != config.width || image.rows != config.height) {
      throw InputError({seq.image_files[index].string() + ": " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                        " pixels, the sequence's first frame has " + std::to_string(config.width) + "x" +
                        std::to_string(config.height)});
    }
    frame.width = image.cols;
    frame.height = image.rows;
    frame.channels = 1;
    frame.pixels.assign(image.data, image.data + image.total());
    render::apply_noise(frame, config.noise, noise, noise_stream);
    r.noise_sigma.push_back(config.noise.random_walk.enabled ? noise.walk.sigma : config.noise.gaussian_sigma);
    r.pixels_read += static_cast<std::int64_t>(frame.pixels.size());

    // KITTI's monocular set-up: the distance travelled between frames from the ground truth
    // (a unit step for a sequence without poses, whose estimate is then up to scale).
    double scale = 1.0;
    if (scored) {
      r.truth.push_back(first_inverse * seq.poses[index]);
      scale = k == 0 ? 0.0 : (r.truth[k].translation() - r.truth[k - 1].translation()).norm();
    }
    const cv::Mat noisy(frame.height, frame.width, CV_8UC1, frame.pixels.data());
    const navigate::VoStepResult step = navigate::vo_step(state, noisy.clone(), scale, params);
    r.times.push_back(seq.times.empty() ? 0.1 * static_cast<double>(index) : seq.times[index]);
    check_vo_pose(step.pose, "sequence", "vo", sim::from_seconds(r.times.back()));
    r.estimate.push_back(step.pose);
    r.pose_updates += step.pose_updated;
    r.tracked += static_cast<std::int64_t>(step.tracked);
    r.detected += static_cast<std::int64_t>(step.detected);
    r.redetections += step.redetected;
    r.work += step.work;
    if (on_frame) on_frame(k + 1, config.frames);
  }
  return r;
}

}  // namespace mite::scenarios
