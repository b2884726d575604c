#pragma once
// A scenario run that the Python user steps (mite.Simulation): a scenarios::ScenarioRun and
// what the user reads of it between steps. Reading never changes the run: frames and label
// passes rendered on request use copies (of the camera's noise state, of the scene), and the
// ledger is read as booked, so a stepped run gives the bits of `mite run`.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/image.hpp"
#include "render/renderer.hpp"
#include "robot_control.hpp"
#include "scenario_input.hpp"
#include "scenarios/run/runner.hpp"
#include "user_tasks.hpp"

namespace mite::scenarios {
struct RobotRun;
}

namespace mite::python {

struct ImuReading {
  std::int64_t time_ns = 0;
  std::array<double, 3> specific_force_m_s2{};
  std::array<double, 3> angular_rate_rad_s{};
};

class Simulation {
 public:
  // Outputs (report.json, energy CSVs, ...) go to `out_dir` when finish() is called.
  Simulation(const ScenarioInput& input, const std::string& out_dir);
  ~Simulation();

  // Runs every event up to `t_ns` (at most the scenario's duration). Throws SimulationFailure.
  void advance_until(std::int64_t t_ns);
  std::int64_t now_ns() const;
  bool ended() const { return run_->ended(); }  // the duration reached, or every mission ended
  std::int64_t duration_ns() const { return config_.duration; }
  std::uint64_t trace_hash() const;  // of everything recorded so far
  // Runs to the end, books, writes the outputs and returns report.json's content.
  nlohmann::json finish();
  const scenarios::ScenarioConfig& config() const { return config_; }

  std::size_t robot_count() const { return config_.robots.size(); }
  const std::string& robot_name(std::size_t robot) const;
  // Position (3), orientation w x y z (4), linear (3) and angular (3) velocity, in the world frame.
  std::array<double, 13> true_state(std::size_t robot) const;
  bool has_camera(std::size_t robot) const;
  std::int64_t exposures(std::size_t robot) const;
  const render::Image& latest_frame(std::size_t robot) const;
  // What the camera sees now, from the robot's current pose: the noise-free image, and the noisy
  // one its next exposure would give if taken now (from a copy of its noise state).
  std::pair<render::Image, render::Image> render_now(std::size_t robot) const;
  // The label pass (object and class id per pixel) from the camera pose of the latest exposure,
  // the other robots where they are now.
  render::LabelImage latest_labels(std::size_t robot) const;
  // The IMU samples taken since the last call.
  std::vector<ImuReading> take_imu(std::size_t robot);
  // The ledger as booked so far, battery and the time booked up to.
  nlohmann::json energy(std::size_t robot) const;
  // The user's own computation, started now (user_tasks.hpp). Throws std::invalid_argument for a
  // name that one of the robot's configured tasks has.
  std::shared_ptr<Submission> submit(std::size_t robot, const std::string& name, const energy::TaskWork& work,
                                     energy::PlacementPolicy policy, const energy::AdaptiveRule& rule);
  // A command applied now, after every event of the current time (at t = 0 before the first
  // step, the events due at 0 run first), as a command scheduled for now would be.
  void command(std::size_t robot, const scenarios::MotionCommand& command);
  // Commands, the estimated state and the mission's observation (robot_control.hpp).
  RobotControl& control();
  const RobotControl& control() const { return *control_; }

 private:
  const scenarios::RobotRun& robot(std::size_t index) const;
  const scenarios::RobotRun& camera_robot(std::size_t index) const;

  scenarios::ScenarioConfig config_;
  std::unique_ptr<scenarios::ScenarioRun> run_;
  std::vector<std::vector<ImuReading>> imu_;  // per robot, since the last take_imu
  UserTasks user_tasks_;
  std::unique_ptr<RobotControl> control_;
  bool finished_ = false;
};

}  // namespace mite::python
