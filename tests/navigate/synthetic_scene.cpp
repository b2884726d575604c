#include "tests/navigate/synthetic_scene.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace mite::navigate::testing {

SyntheticRoom::SyntheticRoom(const RoomParams& params) : params_(params) {
  sim::RandomStream rng(params.seed, "tests/navigate/room/texture");
  cv::Mat texture(params.texture_size, params.texture_size, CV_8UC1, cv::Scalar(128));
  for (int i = 0; i < params.rectangles; ++i) {
    const int w = static_cast<int>(rng.uniform_int(4, 40));
    const int h = static_cast<int>(rng.uniform_int(4, 40));
    const int x = static_cast<int>(rng.uniform_int(0, params.texture_size - w - 1));
    const int y = static_cast<int>(rng.uniform_int(0, params.texture_size - h - 1));
    const int grey = static_cast<int>(rng.uniform_int(20, 235));
    cv::rectangle(texture, cv::Rect(x, y, w, h), cv::Scalar(grey), cv::FILLED);
  }
  texture.convertTo(texture_, CV_32F);
}

double SyntheticRoom::texture(double u, double v) const {
  // Bilinear, wrapping: the texture tiles every wall.
  const int n = params_.texture_size;
  const double x = u * params_.texels_per_metre;
  const double y = v * params_.texels_per_metre;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  auto wrap = [n](double c) { return static_cast<int>(((static_cast<long long>(c) % n) + n) % n); };
  const int x0 = wrap(fx), x1 = wrap(fx + 1), y0 = wrap(fy), y1 = wrap(fy + 1);
  const double a = texture_.at<float>(y0, x0), b = texture_.at<float>(y0, x1);
  const double c = texture_.at<float>(y1, x0), d = texture_.at<float>(y1, x1);
  return (a * (1 - ax) + b * ax) * (1 - ay) + (c * (1 - ax) + d * ax) * ay;
}

namespace {

// Distance along `direction` to the nearest wall, and which wall (axis, side).
struct Hit {
  double t = std::numeric_limits<double>::infinity();
  int axis = 0;
  int side = 0;
};

Hit intersect(const RoomParams& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double lo[3] = {p.x_min, p.y_min, p.z_min};
  const double hi[3] = {p.x_max, p.y_max, p.z_max};
  Hit hit;
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0.0) continue;
    const double plane = d[axis] > 0.0 ? hi[axis] : lo[axis];
    const double t = (plane - o[axis]) / d[axis];
    if (t > 0.0 && t < hit.t) hit = {t, axis, d[axis] > 0.0 ? 1 : 0};
  }
  return hit;
}

}  // namespace

Eigen::Vector3d SyntheticRoom::cast(const Pose& pose, const PinholeIntrinsics& camera, double u, double v) const {
  const Eigen::Vector3d ray_camera((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
  const Eigen::Vector3d direction = pose.linear() * ray_camera;
  const Eigen::Vector3d origin = pose.translation();
  const Hit hit = intersect(params_, origin, direction);
  return origin + hit.t * direction;
}

double SyntheticRoom::shade(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  const Hit hit = intersect(params_, origin, direction);
  const Eigen::Vector3d p = origin + hit.t * direction;
  // The two in-plane coordinates, offset per wall so walls do not share the same pattern.
  const int a = (hit.axis + 1) % 3, b = (hit.axis + 2) % 3;
  const double offset = 3.7 * (2 * hit.axis + hit.side);
  const double brightness = 0.75 + 0.05 * (2 * hit.axis + hit.side);  // walls differ slightly
  return brightness * texture(p[a] + offset, p[b] + 1.3 * offset);
}

cv::Mat SyntheticRoom::render(const Pose& pose, const PinholeIntrinsics& camera, cv::Size size) const {
  cv::Mat image(size, CV_8UC1);
  const int s = std::max(1, params_.supersampling);
  const Eigen::Matrix3d r = pose.linear();
  const Eigen::Vector3d origin = pose.translation();
  for (int y = 0; y < size.height; ++y) {
    unsigned char* row = image.ptr<unsigned char>(y);
    for (int x = 0; x < size.width; ++x) {
      double sum = 0.0;
      for (int sy = 0; sy < s; ++sy) {
        for (int sx = 0; sx < s; ++sx) {
          const double u = x - 0.5 + (sx + 0.5) / s;
          const double v = y - 0.5 + (sy + 0.5) / s;
          const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
          sum += shade(origin, r * ray);
        }
      }
      row[x] = cv::saturate_cast<unsigned char>(sum / (s * s));
    }
  }
  return image;
}

std::optional<cv::Point2d> SyntheticRoom::project(const Pose& pose, const PinholeIntrinsics& camera,
                                                  const Eigen::Vector3d& world) {
  const Eigen::Vector3d c = pose.inverse() * world;
  if (c.z() <= 1e-6) return std::nullopt;
  return cv::Point2d(camera.fx * c.x() / c.z() + camera.cx, camera.fy * c.y() / c.z() + camera.cy);
}

PinholeIntrinsics test_camera(cv::Size size) {
  const double f = 0.8 * size.width;
  return {f, f, (size.width - 1) / 2.0, (size.height - 1) / 2.0};
}

VoParams test_vo_params(cv::Size size) {
  VoParams params;
  params.camera = test_camera(size);
  params.detector.kind = DetectorKind::fast_dt;
  params.detector.dynamic_threshold.initial_threshold = 20.0;
  params.detector.dynamic_threshold.count_lo = 120;
  params.detector.dynamic_threshold.count_hi = 300;
  params.klt.window = 15;
  params.min_tracked = 60;
  return params;
}

Pose pose_from_yaw(double yaw, const Eigen::Vector3d& position) {
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = position;
  return pose;
}

Trajectory forward_trajectory(int frames, double step, double yaw_rate) {
  Trajectory poses;
  double yaw = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  for (int i = 0; i < frames; ++i) {
    const double sway = 0.05 * std::sin(0.3 * i);
    poses.push_back(pose_from_yaw(yaw, position + Eigen::Vector3d(sway, 0.02 * std::sin(0.2 * i), 0.0)));
    yaw += yaw_rate;
    position += step * Eigen::Vector3d(std::sin(yaw), 0.0, std::cos(yaw));
  }
  return poses;
}

cv::Mat add_gaussian_noise(const cv::Mat& image, double sigma, sim::RandomStream& stream) {
  cv::Mat noisy(image.size(), CV_8UC1);
  for (int y = 0; y < image.rows; ++y) {
    const unsigned char* in = image.ptr<unsigned char>(y);
    unsigned char* out = noisy.ptr<unsigned char>(y);
    for (int x = 0; x < image.cols; ++x) {
      out[x] = cv::saturate_cast<unsigned char>(std::lround(in[x] + sigma * stream.normal()));
    }
  }
  return noisy;
}

}  // namespace mite::navigate::testing
