#pragma once
// A camera rig: a carrier that follows a WaypointPath exactly, for controlled camera
// experiments. In the world it is an ODE kinematic body: it pushes what it meets but nothing
// pushes it back, and gravity does not act on it. Before each physics step the runner calls
// apply_controls(now), which puts the body on the path at `now` and gives it the path's
// velocities, so ODE carries it along the path during the step.
//
// A commanded rig (RigParams::start set, no path) is driven by velocities instead: the caller
// gives it a KinematicTwist (robots/goal_control.hpp) before each step, and ODE moves it by that
// twist during the step. Nothing would stop a kinematic body at a wall, so before each step the
// rig checks where the twist would take its box against the world's obstacles and takes only
// the share of the step that keeps it out (it touches the wall, which counts as a bump, and
// stays in front of it; a command away from the wall moves it again). A scripted rig follows
// its path exactly, through whatever is on it: its path is the experiment.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "robots/goal_control.hpp"
#include "sim/problems.hpp"
#include "robots/waypoint_path.hpp"
#include "sim/world.hpp"

namespace mite::robots {

struct RigParams {
  std::string name = "rig";
  WaypointPath path;  // a scripted rig: at least one waypoint
  std::optional<sim::Pose> start;  // a commanded rig: where it starts (level: only its yaw is kept); no path
  Eigen::Vector3d body_size_m{0.03, 0.03, 0.02};  // collision and render box; assumption
  double mass_kg = 0.1;  // ODE needs one for a kinematic body; it never acts

  // path/waypoints/<i>/... (a scripted rig), start (a commanded one), body_size_m/<k>, mass_kg
  sim::Problems validate() const;
};

class Rig {
 public:
  // Adds the kinematic body at the path's start. Throws std::invalid_argument with the
  // problems of validate().
  Rig(sim::World& world, const RigParams& params);

  // A scripted rig: onto the path at `now`. A commanded one: keeps the last twist.
  void apply_controls(sim::Time now);
  // A commanded rig: moves by `twist` from now on (until the next call). No effect once disabled.
  // Throws std::logic_error for a scripted rig, sim::NumericDivergence for a non-finite twist.
  void set_twist(const KinematicTwist& twist);
  bool commanded() const { return params_.start.has_value(); }
  // A rig has no actuators to switch off: disabling stops it where it is.
  void disable();
  bool disabled() const { return disabled_; }

  const RigParams& params() const { return params_; }
  sim::BodyIndex body() const { return body_; }
  sim::BodyState state() const { return world_.body_state(body_); }

 private:
  struct StepShares {
    double linear = 1.0, turn = 1.0;  // of the twist's velocity and yaw rate, each in [0, 1]
  };
  StepShares free_shares_of_step() const;

  sim::World& world_;
  RigParams params_;
  sim::BodyIndex body_;
  bool disabled_ = false;
  KinematicTwist twist_;
};

}  // namespace mite::robots
