#pragma once
// The runner's one view of a robot, whatever its kind: the body it reports, what it does
// before and after each physics step, the mechanical work its actuators did, and how it stops.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "autonomy/estimate/state_estimator.hpp"
#include "robots/actuator_work.hpp"
#include "scenarios/config/config.hpp"
#include "sim/world.hpp"

namespace mite::scenarios {

// What a robot in mission control (RobotConfig::control == ControlMode::mission) is told to do.
struct MotionCommand {                 // ground-plane goal in world metres
  bool hold = true;                    // true: stay where you are (no goal)
  Eigen::Vector2d goal_m{0, 0};
  double speed_m_s = 0.2;              // cruise speed towards the goal
  std::optional<double> yaw_rad;       // heading to hold (none: face the direction of travel)
};

class RobotModel {
 public:
  virtual ~RobotModel() = default;
  // The body whose pose and velocity the report, trace and camera use.
  virtual sim::BodyIndex body() const = 0;
  // `step_start` is the time at the start of the physics step about to be taken.
  virtual void apply_controls(sim::Time step_start) = 0;
  virtual void after_step() = 0;
  // Cumulative mechanical work per actuator since the start.
  virtual std::vector<robots::ActuatorWork> actuator_work() const = 0;
  // The battery is empty: actuators off, permanently.
  virtual void disable() = 0;

  // Mission control. A robot in script control (its waypoints, command or gait) and a plain body
  // ignore command and set_feedback; a robot in mission control holds where it starts until its
  // first command, then steers towards the goal on its feedback state. Bumps are counted for
  // every robot kind but the plain body, whatever its control.
  virtual void command(const MotionCommand&) {}                    // ignored by scripted robots
  // The state its controllers act on, from now until the next call. Until the first call it is
  // the body's true state, read at every step.
  virtual void set_feedback(const estimate::EstimatedState&) {}    // the state its controllers act on
  // Contacts with obstacles so far: physics steps in which one of the robot's bodies touched an
  // obstacle (not the ground) after a step in which none did (sim::World::obstacle_contacts).
  virtual std::int64_t bumps() const { return 0; }                 // contacts with obstacles so far
};

// Builds the robot of `config` in `world` (which must outlive it).
std::unique_ptr<RobotModel> make_robot_model(sim::World& world, const RobotConfig& config);

}  // namespace mite::scenarios
