#include "autonomy/navigate/kitti_io.hpp"

#include "render/image_codecs.hpp"
#include "sim/output_file.hpp"
#include "render/image_header.hpp"

#include <opencv2/imgcodecs.hpp>  // the cv::IMREAD_* flags only

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "sim/bounded_file.hpp"
#include "sim/printable.hpp"

namespace mite::navigate {

namespace fs = std::filesystem;

namespace {

// Bad input (exit 2): the file (escaped) and line; messages never quote the file's text.
[[noreturn]] void fail(const fs::path& path, std::size_t line, const std::string& what) {
  std::string where = sim::printable(path.string());
  if (line > 0) where += ":" + std::to_string(line);
  throw sim::BadInputFile(where + ": " + what);
}

std::vector<std::string> split_whitespace(const std::string& line) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t begin = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > begin) tokens.push_back(line.substr(begin, i - begin));
  }
  return tokens;
}

double parse_number(const std::string& token, const fs::path& path, std::size_t line, std::size_t field) {
  double value = 0.0;
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(value)) {
    fail(path, line, "field " + std::to_string(field) + " is not a finite number");
  }
  return value;
}

ProjectionMatrix parse_matrix(const std::vector<std::string>& tokens, std::size_t first, const fs::path& path,
                              std::size_t line) {
  if (tokens.size() - first != 12) {
    fail(path, line, "expected 12 numbers (a 3 x 4 row-major matrix), got " + std::to_string(tokens.size() - first));
  }
  ProjectionMatrix m;
  for (int k = 0; k < 12; ++k) {
    const std::size_t field = first + static_cast<std::size_t>(k);
    m(k / 4, k % 4) = parse_number(tokens[field], path, line, field + 1);
  }
  return m;
}

// Calls on_line(tokens, line_number) for every non-blank line of a text file, read whole and
// bounded (kMaxKittiTextBytes).
template <typename OnLine>
void for_each_line(const fs::path& path, const char* what, OnLine on_line) {
  std::string text;
  try {
    text = sim::read_file_bounded(path, kMaxKittiTextBytes);
  } catch (const sim::BadInputFile& e) {
    throw sim::BadInputFile(e.what() + std::string(" (") + what + ")");
  }
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto tokens = split_whitespace(line);
    if (!tokens.empty()) on_line(tokens, number);
  }
}

std::string format_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

void write_matrix(std::ostream& out, const ProjectionMatrix& m) {
  for (int k = 0; k < 12; ++k) {
    if (k > 0) out << ' ';
    out << format_number(m(k / 4, k % 4));
  }
}


std::string two_digit(int id) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%02d", id);
  return buffer;
}

std::string frame_name(std::size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%06zu.png", index);
  return buffer;
}

}  // namespace

const ProjectionMatrix& KittiCalibration::p0() const {
  const auto it = entries.find("P0");
  if (it == entries.end()) throw std::runtime_error("KITTI calibration has no P0");
  return it->second;
}

PinholeIntrinsics KittiCalibration::camera0() const {
  const ProjectionMatrix& p = p0();
  return {p(0, 0), p(1, 1), p(0, 2), p(1, 2)};
}

KittiCalibration read_kitti_calibration(const fs::path& path) {
  KittiCalibration calibration;
  for_each_line(path, "KITTI calibration file", [&](const std::vector<std::string>& tokens, std::size_t number) {
    const std::string& key = tokens[0];
    if (key.size() < 2 || key.back() != ':') fail(path, number, "expected 'NAME: 12 numbers'");
    const std::string name = key.substr(0, key.size() - 1);
    if (calibration.entries.count(name) != 0) fail(path, number, "duplicate entry " + sim::printable(name));
    calibration.entries.emplace(name, parse_matrix(tokens, 1, path, number));
  });
  if (calibration.entries.count("P0") == 0) fail(path, 0, "no P0 entry (the left greyscale camera's projection matrix)");
  const ProjectionMatrix& p0 = calibration.entries.at("P0");
  if (!(p0(0, 0) > 0.0) || !(p0(1, 1) > 0.0)) fail(path, 0, "P0 has a non-positive focal length");
  return calibration;
}

void write_kitti_calibration(const fs::path& path, const KittiCalibration& calibration) {
  if (calibration.entries.count("P0") == 0) fail(path, 0, "refusing to write a calibration without P0");
  std::ostringstream out;
  for (const auto& [name, matrix] : calibration.entries) {
    out << name << ": ";
    write_matrix(out, matrix);
    out << '\n';
  }
  sim::write_file_atomic(path.string(), out.str());
}

Trajectory read_kitti_poses(const fs::path& path) {
  Trajectory poses;
  for_each_line(path, "KITTI pose file", [&](const std::vector<std::string>& tokens, std::size_t number) {
    const ProjectionMatrix m = parse_matrix(tokens, 0, path, number);
    Pose pose = Pose::Identity();
    pose.linear() = m.leftCols<3>();
    pose.translation() = m.col(3);
    poses.push_back(pose);
  });
  return poses;
}

void write_kitti_poses(const fs::path& path, const Trajectory& poses) {
  std::ostringstream out;
  for (const Pose& pose : poses) {
    ProjectionMatrix m;
    m.leftCols<3>() = pose.linear();
    m.col(3) = pose.translation();
    write_matrix(out, m);
    out << '\n';
  }
  sim::write_file_atomic(path.string(), out.str());
}

void write_kitti_times(const fs::path& path, const std::vector<double>& times) {
  std::ostringstream out;
  for (double t : times) out << format_number(t) << '\n';
  sim::write_file_atomic(path.string(), out.str());
}

KittiPaths kitti_paths(const fs::path& root, int sequence_id) {
  if (sequence_id < 0 || sequence_id > 99) throw std::invalid_argument("KITTI sequence id must be in [0, 99]");
  return {root / "sequences" / two_digit(sequence_id), root / "poses" / (two_digit(sequence_id) + ".txt")};
}

KittiSequence read_kitti_sequence(const fs::path& sequence_directory, const fs::path& poses_file) {
  KittiSequence sequence;
  sequence.directory = sequence_directory;
  const fs::path image_dir = sequence_directory / "image_0";
  std::error_code ec;
  if (!fs::is_directory(image_dir, ec)) fail(image_dir, 0, "missing KITTI image directory");

  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(image_dir)) {
    if (entry.path().extension() == ".png") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) fail(image_dir, 0, "no .png frames");
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != frame_name(i)) {
      fail(image_dir / frame_name(i), 0, "missing frame (frames must be numbered 000000.png upwards without gaps; found " +
                                             sim::printable(names[i]) + " instead)");
    }
    sequence.image_files.push_back(image_dir / names[i]);
  }

  sequence.calibration = read_kitti_calibration(sequence_directory / "calib.txt");

  const fs::path times_file = sequence_directory / "times.txt";
  if (fs::exists(times_file, ec)) {
    for_each_line(times_file, "KITTI times file", [&](const std::vector<std::string>& tokens, std::size_t number) {
      if (tokens.size() != 1) fail(times_file, number, "expected one timestamp per line");
      sequence.times.push_back(parse_number(tokens[0], times_file, number, 1));
    });
    if (sequence.times.size() != sequence.image_files.size()) {
      fail(times_file, 0, "has " + std::to_string(sequence.times.size()) + " timestamps for " +
                              std::to_string(sequence.image_files.size()) + " frames");
    }
  }

  if (!poses_file.empty()) {
    sequence.poses = read_kitti_poses(poses_file);
    if (sequence.poses.size() != sequence.image_files.size()) {
      fail(poses_file, 0, "has " + std::to_string(sequence.poses.size()) + " poses for " +
                              std::to_string(sequence.image_files.size()) + " frames in " + image_dir.string());
    }
  }
  return sequence;
}

KittiSequence read_kitti_sequence(const fs::path& root, int sequence_id) {
  const KittiPaths paths = kitti_paths(root, sequence_id);
  std::error_code ec;
  if (!fs::exists(paths.poses_file, ec)) fail(paths.poses_file, 0, "missing KITTI pose file");
  return read_kitti_sequence(paths.sequence_directory, paths.poses_file);
}

cv::Mat load_kitti_image(const KittiSequence& sequence, std::size_t index) {
  if (index >= sequence.image_files.size()) {
    throw std::out_of_range("load_kitti_image: frame " + std::to_string(index) + " of a sequence with " +
                            std::to_string(sequence.image_files.size()) + " frames");
  }
  const fs::path& path = sequence.image_files[index];
  const render::ImageLimits limits;
  const std::vector<std::uint8_t> bytes = sim::read_bytes_bounded(path, limits.max_file_bytes);
  render::check_image_header(bytes, path.string(), limits);  // bounded before decoding
  cv::Mat image = render::imdecode_bytes(bytes, cv::IMREAD_GRAYSCALE);
  if (image.empty()) fail(path, 0, "cannot decode the PNG");
  return image;
}

void write_kitti_sequence(const fs::path& root, int sequence_id, const std::vector<cv::Mat>& images,
                          const KittiCalibration& calibration, const Trajectory& poses, double frame_interval_s) {
  const KittiPaths paths = kitti_paths(root, sequence_id);
  if (!poses.empty() && poses.size() != images.size()) {
    throw std::invalid_argument("write_kitti_sequence: " + std::to_string(poses.size()) + " poses for " +
                                std::to_string(images.size()) + " images");
  }
  const fs::path image_dir = paths.sequence_directory / "image_0";
  fs::create_directories(image_dir);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const fs::path file = image_dir / frame_name(i);
    if (images[i].empty() || images[i].type() != CV_8UC1) fail(file, 0, "refusing to write: not an 8-bit single-channel image");
    render::write_png_file(file.string(), images[i]);
  }
  write_kitti_calibration(paths.sequence_directory / "calib.txt", calibration);
  std::vector<double> times;
  for (std::size_t i = 0; i < images.size(); ++i) times.push_back(static_cast<double>(i) * frame_interval_s);
  write_kitti_times(paths.sequence_directory / "times.txt", times);
  if (!poses.empty()) {
    fs::create_directories(paths.poses_file.parent_path());
    write_kitti_poses(paths.poses_file, poses);
  }
}

KittiCalibration monocular_calibration(const PinholeIntrinsics& camera) {
  ProjectionMatrix p = ProjectionMatrix::Zero();
  p(0, 0) = camera.fx;
  p(1, 1) = camera.fy;
  p(0, 2) = camera.cx;
  p(1, 2) = camera.cy;
  p(2, 2) = 1.0;
  KittiCalibration calibration;
  for (const char* name : {"P0", "P1", "P2", "P3"}) calibration.entries.emplace(name, p);
  return calibration;
}

}  // namespace mite::navigate
