#include "scenarios/kitti_vo/kitti_vo_config.hpp"

#include <exception>

#include "scenarios/learn/json_document.hpp"
#include "scenarios/config/input_files.hpp"
#include "scenarios/config/load.hpp"
#include "scenarios/config/read_energy.hpp"
#include "scenarios/config/read_camera.hpp"
#include "scenarios/config/read_tasks.hpp"
#include "sim/sha256.hpp"

namespace mite::scenarios {

namespace fs = std::filesystem;

namespace {

fs::path relative_to(const std::string& file, const fs::path& base_dir) {
  const fs::path p(file);
  return p.is_absolute() ? p : base_dir / p;
}

// The sequence's files: a KITTI reader problem names the file and line; it is reported under
// the key that named the folder.
void read_sequence(KittiVoConfig& c, const fs::path& directory, const fs::path& poses, Problems& problems) {
  try {
    c.sequence = navigate::read_kitti_sequence(directory, poses);
  } catch (const std::exception& e) {
    problems.add(poses.empty() ? "/sequence" : "/sequence, /poses", e.what());
    return;
  }
  if (c.sequence.image_files.empty()) {
    problems.add("/sequence", directory.string() + "/image_0: no frames");
    return;
  }
  try {
    const cv::Mat first = navigate::load_kitti_image(c.sequence, 0);
    c.width = first.cols;
    c.height = first.rows;
  } catch (const std::exception& e) {
    problems.add("/sequence", e.what());
  }
}

}  // namespace

KittiVoConfig load_kitti_vo_file(const std::string& path, const std::vector<std::string>& overrides,
                                 std::optional<std::uint64_t> seed) {
  Json doc = parse_document(read_document_file(path), path);
  std::vector<std::string> override_problems;
  for (const auto& argument : overrides) {
    try {
      apply_pointer_override(doc, parse_override(argument), override_problems);
    } catch (const InputError& e) {
      for (const auto& p : e.problems()) override_problems.push_back(p);
    }
  }
  if (seed) doc["seed"] = *seed;
  if (!override_problems.empty()) throw InputError(override_problems);

  KittiVoConfig c;
  c.source = path;
  const fs::path base_dir = fs::path(path).parent_path();
  Problems problems;
  ObjectReader root(&doc, "", problems);
  const std::string sequence = root.string("sequence", "");
  if (sequence.empty()) problems.add("/sequence", "missing: the KITTI sequence folder (image_0/, calib.txt, times.txt)");
  const std::string poses = root.string("poses", "");
  c.seed = root.unsigned_integer("seed", 1);
  const std::int64_t first = root.integer("first_frame", 0, 0, 10'000'000);
  const std::int64_t count = root.integer("frames", 0, 0, 10'000'000);
  if (!sequence.empty()) read_sequence(c, relative_to(sequence, base_dir), poses.empty() ? fs::path() : relative_to(poses, base_dir), problems);
  c.noise = read_noise(root.object("noise"), problems);

  std::optional<CameraSetup> camera;
  if (!c.sequence.image_files.empty()) {
    camera.emplace();
    const navigate::PinholeIntrinsics k = c.sequence.calibration.camera0();
    auto& in = camera->config.camera.intrinsics;
    in.fx = k.fx;
    in.fy = k.fy;
    in.cx = k.cx;
    in.cy = k.cy;
    in.width = c.width;
    in.height = c.height;
  }
  ObjectReader vo = root.object("visual_odometry");
  InputFiles files(base_dir);  // a SLIPD mask is read as a scenario's is: bounded, resolved against this file
  c.visual_odometry = read_visual_odometry(vo, camera, files, problems);
  vo.finish();
  if (c.visual_odometry.scale_source != ScaleSource::truth)
    problems.add("/visual_odometry/scale_source", std::string("\"") + to_string(c.visual_odometry.scale_source) +
                                                      "\" needs a robot (its IMU or state estimate); a KITTI sequence run takes its scale from the poses (\"truth\")");
  c.prices = read_prices(root.object("prices"), problems);
  ObjectReader outputs = root.object("outputs");
  c.output_dir = outputs.string("dir", c.output_dir);
  outputs.finish();
  root.finish();

  const std::size_t available = c.sequence.image_files.size();
  if (available > 0) {
    if (static_cast<std::size_t>(first) >= available) {
      problems.add("/first_frame", "the sequence has " + std::to_string(available) + " frames, got " + std::to_string(first));
    } else {
      c.first_frame = static_cast<std::size_t>(first);
      c.frames = count == 0 ? available - c.first_frame : static_cast<std::size_t>(count);
      if (c.first_frame + c.frames > available)
        problems.add("/frames", std::to_string(c.frames) + " frames from frame " + std::to_string(first) + " run past the sequence's " +
                                    std::to_string(available));
    }
  }
  if (!problems.empty()) throw InputError(problems.messages);
  c.document = doc;
  c.sha256 = sim::sha256_hex(doc.dump());
  return c;
}

}  // namespace mite::scenarios
