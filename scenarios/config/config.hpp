#pragma once
// The validated, immutable description of a run (MuJoCo's "model"): everything the runner
// needs, already checked. Run state lives in the runner, never here.
#include <cstdint>
#include <string>
#include <vector>

#include <memory>
#include <any>
#include <optional>

#include <nlohmann/json.hpp>

#include "energy/account.hpp"
#include "energy/cost_model.hpp"
#include "energy/placement.hpp"
#include "autonomy/navigate/visual_odometry.hpp"
#include "render/exposure.hpp"
#include "robots/camera_mount.hpp"
#include "robots/altimeter.hpp"
#include "robots/imu.hpp"
#include "robots/quadrotor.hpp"
#include "robots/radio.hpp"
#include "robots/rig.hpp"
#include "robots/walker.hpp"
#include "sim/time.hpp"
#include "sim/world.hpp"

namespace mite::classify {
struct Classifier;
}

namespace mite::scenarios {

// Where visual odometry's translation scale comes from: the distance the camera really moved
// between frames (the classic KITTI monocular set-up, an oracle), the robot's own IMU
// dead-reckoned from its true state at the first frame (autonomy/navigate/inertial_odometry.hpp,
// never corrected), or the robot's state estimate (its mission's estimator: IMU propagation
// corrected by VO's own delivered poses, autonomy/estimate), or the floor seen by the camera at
// a known height (autonomy/navigate/ground_plane.hpp).
enum class ScaleSource { truth, imu, estimate, ground_plane };
const char* to_string(ScaleSource source);

// Visual odometry on the robot's camera frames (autonomy/navigate).
struct VisualOdometryConfig {
  navigate::VoParams params;  // camera intrinsics are the robot camera's
  ScaleSource scale_source = ScaleSource::truth;
  // Scale source "estimate" on a robot whose mission reads the truth (state_source "truth", the
  // oracle baseline): the state its controllers act on is the true one (set when the robot's
  // tasks are linked).
  bool controllers_read_truth = false;
  // Scale source "ground_plane": the camera's height above the floor as the robot's design
  // states it (ground_plane/camera_height_m); none: the height in the robot's state estimate
  // (a ground robot's start height with its mount, a flying robot's altimeter-fused height).
  std::optional<double> camera_height_m;
};

// A classifier on the robot's camera frames: whenever a card fills enough of the view, the crop
// around it goes through a trained network (autonomy/classify).
struct ClassifyConfig {
  std::string weights_path;      // weights.safetensors written by `mite train`
  std::int64_t min_pixels = 64;  // a card smaller than this in the frame is not classified
  // The network, loaded once when the scenario is read: every task that names the same file
  // shares it (a run only reads it: inference keeps nothing in the layers, and classify_frame's
  // memo of the op counts is the same for every robot).
  std::shared_ptr<classify::Classifier> classifier;
};

// An offloadable task. Its kind (tasks/KIND.cpp) reads its own keys and runs it: `workload` is
// generic periodic work (MACs, bits) that exercises the placement machinery; `visual_odometry`
// and `classify` run on camera frames and reuse the same machinery with the counts of the work
// they really did.
struct TaskConfig {
  std::string name;
  std::string kind = "workload";
  std::optional<VisualOdometryConfig> visual_odometry;
  std::optional<ClassifyConfig> classify;
  // A kind's own settings when it has no field above (tasks/KIND.cpp reads and uses them).
  std::any settings;
  sim::Time period = sim::kSecond;
  sim::Time phase = 0;  // first invocation
  energy::TaskWork work;
  energy::PlacementPolicy policy = energy::PlacementPolicy::onboard;
  energy::AdaptiveRule adaptive;
};

struct QuadrotorConfig {
  robots::QuadrotorParams params;
  robots::FlightCommand command;  // held for the whole run
};

// How a surface looks to the cameras: a procedural, seeded texture tinted by a colour.
struct AppearanceConfig {
  std::string texture = "value_noise";  // value_noise, random_tiles, checker, stripes, none, file
  std::shared_ptr<const render::Image> image;  // texture "file": the image, read at load time
  double texture_period_m = 0.05;       // metres per texture repeat
  Eigen::Vector3f colour{0.8f, 0.8f, 0.8f};
};

// A flat card carrying an image (a dataset test image with its label, or a PNG): what the
// classifier looks at. Its picture faces the card's local +x.
struct CardConfig {
  std::string name;
  sim::Pose pose;
  double width_m = 0.05;
  double height_m = 0.05;
  std::shared_ptr<const render::Image> image;
  int label = 0;  // the true class
};

struct CameraSetup {
  render::CameraConfig config;  // intrinsics, clipping, noise
  robots::CameraMount mount;
  sim::Time period = 100 * sim::kMillisecond;  // between exposures
  sim::Time phase = 0;
};

struct ImuConfig {
  robots::ImuParams params;
  double power_w = 0.0;  // constant draw while the robot is alive (sensing/imu)
};

// /robots/*/control: who decides where a robot goes. script: its waypoints, quadrotor command or
// gait, as written (the default); mission: it follows the mission's MotionCommands
// (scenarios/run/robot_model.hpp) and holds until the first one.
enum class ControlMode { script, mission };

struct RobotConfig {
  std::string name;
  std::string kind;  // "body", "walker", "quadrotor" or "rig"
  ControlMode control = ControlMode::script;  // walker, quadrotor, rig
  sim::BodySpec body;  // kind "body"
  robots::WalkerParams walker;
  QuadrotorConfig quadrotor;
  robots::RigParams rig;
  robots::RadioParams radio;  // the device; its link rates (sim::LinkParams) time placements
  std::optional<ImuConfig> imu;
  std::optional<robots::AltimeterParams> altimeter;  // a downward range sensor, charged per reading
  std::optional<CameraSetup> camera;
  energy::CostModel prices;
  std::optional<energy::BatteryParams> battery;  // absent: an unlimited supply
  sim::ProcessorParams processor;
  std::vector<TaskConfig> tasks;
};

struct OutputsConfig {
  std::string dir;       // default: out/<scenario name>
  bool trace = false;    // write trace.jsonl
  sim::Time state_interval = 10 * sim::kMillisecond;  // physics state sampled into the trace
  sim::Time energy_interval = 100 * sim::kMillisecond;  // energy-over-time CSV rows
  int frames = 0;  // the first N frames of every camera are written as PNG
  bool kitti = false;  // every camera's frames and true poses in KITTI odometry layout (kitti_export.hpp)
};

// A file the scenario names and mite read (scenarios/config/input_files.hpp): the JSON pointer of the
// naming key, the resolved absolute path, the sha256 of the bytes read.
struct InputFileRecord {
  std::string key;
  std::string path;
  std::string sha256;
};

struct ScenarioConfig {
  std::string name;
  std::uint64_t seed = 0;
  sim::Time duration = 0;
  sim::WorldParams physics;  // dt, gravity, ground, solver, divergence bound, seed
  std::vector<sim::ObstacleSpec> obstacles;
  std::vector<AppearanceConfig> obstacle_appearance;  // one per obstacle
  AppearanceConfig ground_appearance;
  std::vector<CardConfig> cards;
  double ground_extent_m = 20.0;  // the rendered ground is a square of this side
  std::vector<RobotConfig> robots;
  energy::BaseStation base_station;
  // /base_station/channel/shared: every robot's offloaded transfers share one channel (FIFO,
  // robots/shared_channel.hpp) instead of each robot having a private link.
  bool shared_channel = false;
  OutputsConfig outputs;

  nlohmann::json document;  // the effective scenario (after --set and --seed), canonical key order
  std::string sha256;       // of document.dump(): the fingerprint reports carry
  std::string source;       // the file it came from
  std::vector<InputFileRecord> input_files;  // every file it names, as read (report.json /scenario/inputs)
};

}  // namespace mite::scenarios
