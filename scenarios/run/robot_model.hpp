#pragma once
// The runner's one view of a robot, whatever its kind: the body it reports, what it does
// before and after each physics step, the mechanical work its actuators did, and how it stops.
#include <memory>
#include <vector>

#include "robots/actuator_work.hpp"
#include "scenarios/config/config.hpp"
#include "sim/world.hpp"

namespace mite::scenarios {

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
};

// Builds the robot of `config` in `world` (which must outlive it).
std::unique_ptr<RobotModel> make_robot_model(sim::World& world, const RobotConfig& config);

}  // namespace mite::scenarios
