#include "scenarios/config/read_camera.hpp"

#include <cmath>
#include <filesystem>

#include "render/image.hpp"
#include "render/image_header.hpp"
#include "sim/bounded_file.hpp"

#include "scenarios/config/read_robots.hpp"

namespace mite::scenarios {
namespace {
constexpr double kDeg = M_PI / 180.0;
}

std::shared_ptr<const render::Image> read_image_input(InputFiles& files, const std::string& key, const std::string& file) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = files.read(key, file, render::ImageLimits{}.max_file_bytes);
  } catch (const MissingInputFile&) {
    throw;
  } catch (const sim::BadInputFile& e) {
    throw sim::BadInputFile(std::string("image file ") + e.what());
  }
  // The header is checked before anything is decoded (render/image_header.hpp).
  return std::make_shared<const render::Image>(render::decode_image(bytes, files.resolve(file), 1));
}

AppearanceConfig read_appearance(ObjectReader o, const AppearanceConfig& fallback, InputFiles& files,
                                 Problems& problems) {
  AppearanceConfig a;
  a.texture = o.choice("texture", fallback.texture, {"value_noise", "random_tiles", "checker", "stripes", "none", "file"});
  const std::string file = o.string("texture_file", "");
  if (a.texture == "file" || !file.empty()) {
    a.texture = "file";
    if (file.empty()) {
      problems.add(o.path() + "/texture_file", "missing: texture \"file\" needs a texture_file (a PNG)");
    } else {
      try {
        a.image = read_image_input(files, o.path() + "/texture_file", file);
      } catch (const std::exception& e) {
        problems.add(o.path() + "/texture_file", e.what());
      }
    }
  }
  a.texture_period_m = o.number("texture_period_m", fallback.texture_period_m, Range::left_open(0.0, 1e3));
  a.colour = o.vector3("colour", fallback.colour.cast<double>(), Range::closed(0.0, 1.0)).cast<float>();
  o.finish();
  return a;
}

render::NoiseParams read_noise(ObjectReader n, Problems& problems) {
  const std::size_t before = problems.messages.size();
  render::NoiseParams noise;
  noise.sampler = n.choice("sampler", "ziggurat", {"ziggurat", "polar"}) == "polar" ? render::NormalSampler::polar
                                                                                  : render::NormalSampler::ziggurat;
  noise.gaussian_sigma = n.number("gaussian_sigma", 0.0, Range::closed(0.0, 255.0));
  ObjectReader w = n.object("random_walk");
  noise.random_walk.enabled = w.boolean("enabled", w.present());
  noise.random_walk.limit = w.number("limit", noise.random_walk.limit, Range::closed(0.0, 255.0));
  noise.random_walk.initial_sigma = w.number("initial_sigma", 0.0, Range::closed(0.0, 255.0));
  w.finish();
  noise.electrons_per_level = n.number("electrons_per_level", 0.0, Range::non_negative());
  noise.fixed_offset_sigma = n.number("fixed_offset_sigma", 0.0, Range::closed(0.0, 255.0));
  noise.fixed_gain_sigma = n.number("fixed_gain_sigma", 0.0, Range::closed(0.0, 1.0));
  n.finish();
  add_field_problems(problems, n.path(), before, noise.validate());
  return noise;
}

std::optional<CameraSetup> read_camera(ObjectReader o, const robots::CameraMount& mount_fallback, Problems& problems) {
  const std::size_t before = problems.messages.size();
  CameraSetup c;
  const bool enabled = o.boolean("enabled", o.present());
  const double rate = o.number("rate_hz", 10.0, Range::left_open(0.0, 1e4));
  c.period = sim::from_seconds(1.0 / rate);
  c.phase = sim::from_seconds(o.number("phase_s", 0.0, Range::closed(0.0, 1e6)));
  render::FieldOfView fov;
  fov.width = static_cast<int>(o.integer("width", 128, 1, render::kMaxImageSide));
  fov.height = static_cast<int>(o.integer("height", 128, 1, render::kMaxImageSide));
  fov.horizontal_deg = o.number("horizontal_fov_deg", 90.0, Range{0.0, 180.0, true, true});
  if (problems.messages.size() == before) c.config.camera.intrinsics = render::intrinsics_from_fov(fov);
  ObjectReader k = o.object("intrinsics");  // explicit fx, fy, cx, cy replace the field of view
  auto& in = c.config.camera.intrinsics;
  in.fx = k.number("fx", in.fx, Range::positive());
  in.fy = k.number("fy", in.fy, Range::positive());
  in.cx = k.number("cx", in.cx, Range::any());
  in.cy = k.number("cy", in.cy, Range::any());
  k.finish();
  c.config.camera.near_m = o.number("near_m", c.config.camera.near_m, Range::positive());
  c.config.camera.far_m = o.number("far_m", c.config.camera.far_m, Range::positive());

  ObjectReader m = o.object("mount");
  c.mount.position_m = m.vector3("position_m", mount_fallback.position_m, Range::closed(-10.0, 10.0));
  c.mount.yaw_rad = m.number("yaw_deg", mount_fallback.yaw_rad / kDeg, Range::closed(-360.0, 360.0)) * kDeg;
  c.mount.pitch_rad = m.number("pitch_deg", mount_fallback.pitch_rad / kDeg, Range::closed(-90.0, 90.0)) * kDeg;
  c.mount.roll_rad = m.number("roll_deg", mount_fallback.roll_rad / kDeg, Range::closed(-180.0, 180.0)) * kDeg;
  m.finish();

  c.config.noise = read_noise(o.object("noise"), problems);
  o.finish();
  // render/ and robots/ name their own fields; the JSON keys above are the same names.
  add_field_problems(problems, o.path(), before, c.config.camera.validate());
  add_field_problems(problems, o.path() + "/mount", before, c.mount.validate());
  if (!enabled) return std::nullopt;
  return c;
}

}  // namespace mite::scenarios
