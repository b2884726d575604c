#include "scenarios/run/robot_model.hpp"

#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "robots/bump_counter.hpp"
#include "robots/goal_control.hpp"

namespace mite::scenarios {
namespace {

// The mission side of a robot in mission control: the command it follows, the state it steers
// on, and the goal that makes for this step. A hold keeps the feedback pose of the first step
// after it (the start, before any command).
class CommandFollower {
 public:
  void command(const MotionCommand& c) {
    command_ = c;
    hold_.reset();
  }
  void set_feedback(const estimate::EstimatedState& s) { feedback_ = s; }

  robots::GoalFeedback feedback(const sim::BodyState& truth) const {
    if (!feedback_) return {truth.pose.position, truth.linear_velocity, truth.pose.orientation.normalized()};
    return {feedback_->position_m, feedback_->velocity_m_s, feedback_->world_from_body.normalized()};
  }

  robots::GroundGoal goal(const robots::GoalFeedback& feedback) {
    if (!command_.hold) return {command_.goal_m, command_.speed_m_s, command_.yaw_rad};
    if (!hold_)
      hold_ = robots::GroundGoal{feedback.position_m.head<2>(), command_.speed_m_s,
                                 command_.yaw_rad.value_or(robots::yaw_of(feedback.world_from_body))};
    return *hold_;
  }
  bool holding() const { return command_.hold; }

 private:
  MotionCommand command_;  // hold, until the first command
  std::optional<estimate::EstimatedState> feedback_;
  std::optional<robots::GroundGoal> hold_;
};

// A plain rigid body: no actuators.
class BodyModel final : public RobotModel {
 public:
  BodyModel(sim::World& world, const sim::BodySpec& spec) : body_(world.add_body(spec)) {}
  sim::BodyIndex body() const override { return body_; }
  void apply_controls(sim::Time) override {}
  void after_step() override {}
  std::vector<robots::ActuatorWork> actuator_work() const override { return {}; }
  void disable() override {}

 private:
  sim::BodyIndex body_;
};

// What the robots that can take commands share: whether this one follows them (mission
// control), the command and feedback it follows, and its bumps.
class CommandedModel : public RobotModel {
 public:
  void command(const MotionCommand& c) override {
    if (follows_) follower_.command(c);
  }
  void set_feedback(const estimate::EstimatedState& s) override {
    if (follows_) follower_.set_feedback(s);
  }
  std::int64_t bumps() const override { return bumps_->bumps(); }

 protected:
  CommandedModel(sim::World& world, bool follows) : world_(world), follows_(follows) {}
  // The bodies whose contacts with obstacles are bumps (set once, by the derived constructor).
  void watch_bumps(std::vector<sim::BodyIndex> bodies) { bumps_.emplace(std::move(bodies)); }
  void count_bumps() { bumps_->after_step(world_); }

  sim::World& world_;
  const bool follows_;
  CommandFollower follower_;

 private:
  std::optional<robots::BumpCounter> bumps_;
};

class WalkerModel final : public CommandedModel {
 public:
  WalkerModel(sim::World& world, const robots::WalkerParams& params, ControlMode control)
      : CommandedModel(world, control == ControlMode::mission), walker_(world, params) {
    watch_bumps(walker_.bodies());
    steering_params_.arrival_radius_m = 0.02;  // about half the body length
  }
  sim::BodyIndex body() const override { return walker_.chassis(); }
  void apply_controls(sim::Time t) override {
    if (follows_) steer();
    walker_.apply_controls(t);
  }
  void after_step() override {
    walker_.after_step();
    count_bumps();
  }
  std::vector<robots::ActuatorWork> actuator_work() const override { return walker_.actuator_work(); }
  void disable() override { walker_.disable(); }

 private:
  // Stands (legs vertical) while holding or arrived, else walks its gait with the stride
  // differential that turns it towards the goal.
  void steer() {
    const robots::GoalFeedback feedback = follower_.feedback(walker_.chassis_state());
    const robots::WalkerSteering s = robots::walker_steering(steering_params_, follower_.goal(feedback), feedback);
    if (follower_.holding() || s.stand) {
      walker_.set_joint_targets(std::vector<Eigen::Vector2d>(static_cast<std::size_t>(walker_.params().legs), Eigen::Vector2d::Zero()));
      return;
    }
    walker_.clear_joint_targets();
    walker_.set_gait(robots::steered_gait(steering_params_, base_gait_, s.turn));
  }

  robots::Walker walker_;
  std::vector<robots::LegGait> base_gait_ = walker_.params().gait;
  robots::GoalControlParams steering_params_;
};

class QuadrotorModel final : public CommandedModel {
 public:
  QuadrotorModel(sim::World& world, const QuadrotorConfig& config, ControlMode control)
      : CommandedModel(world, control == ControlMode::mission), quadrotor_(world, config.params) {
    watch_bumps({quadrotor_.body()});
    if (!follows_) quadrotor_.command(config.command);
    reference_.position_m = config.params.start_position_m;
    reference_.yaw_rad = config.params.start_yaw_rad;
  }
  sim::BodyIndex body() const override { return quadrotor_.body(); }
  void apply_controls(sim::Time t) override {
    if (follows_ && !quadrotor_.disabled()) steer();
    quadrotor_.apply_controls(t);
  }
  void after_step() override {
    quadrotor_.after_step();
    count_bumps();
  }
  std::vector<robots::ActuatorWork> actuator_work() const override { return quadrotor_.actuator_work(); }
  void disable() override { quadrotor_.disable(); }

 private:
  // The reference moves towards the goal at the hover height it started at; the position loop
  // follows it on the feedback state.
  void steer() {
    const robots::GoalFeedback feedback = follower_.feedback(quadrotor_.state().body);
    const double dt_s = sim::to_seconds(world_.params().dt);
    reference_ = robots::advance_reference(guidance_, reference_, follower_.goal(feedback), feedback,
                                           quadrotor_.params().start_position_m.z(), dt_s);
    quadrotor_.set_position_feedback(robots::PositionFeedback{feedback.position_m, feedback.velocity_m_s});
    quadrotor_.command(robots::PositionCommand{reference_.position_m, reference_.yaw_rad, reference_.velocity_m_s});
  }

  robots::Quadrotor quadrotor_;
  robots::GoalControlParams guidance_;
  robots::FlightReference reference_;
};

// A commanded rig (a start pose, no path) follows commands; a scripted one its path.
class RigModel final : public CommandedModel {
 public:
  RigModel(sim::World& world, const robots::RigParams& params)
      : CommandedModel(world, params.start.has_value()), rig_(world, params) {
    watch_bumps({rig_.body()});
  }
  sim::BodyIndex body() const override { return rig_.body(); }
  void apply_controls(sim::Time t) override {
    if (follows_ && !rig_.disabled()) {
      const robots::GoalFeedback feedback = follower_.feedback(rig_.state());
      rig_.set_twist(robots::rig_twist(drive_, follower_.goal(feedback), feedback, rig_.params().start->position.z()));
    }
    rig_.apply_controls(t);
  }
  void after_step() override { count_bumps(); }
  std::vector<robots::ActuatorWork> actuator_work() const override { return {}; }
  void disable() override { rig_.disable(); }

 private:
  robots::Rig rig_;
  robots::GoalControlParams drive_;
};

}  // namespace

std::unique_ptr<RobotModel> make_robot_model(sim::World& world, const RobotConfig& config) {
  if (config.kind == "walker") return std::make_unique<WalkerModel>(world, config.walker, config.control);
  if (config.kind == "quadrotor") return std::make_unique<QuadrotorModel>(world, config.quadrotor, config.control);
  if (config.kind == "rig") {
    if ((config.control == ControlMode::mission) != config.rig.start.has_value())
      throw std::invalid_argument("rig '" + config.name + "': a rig in mission control needs a start pose and no path, "
                                  "a scripted one a path and no start pose");
    return std::make_unique<RigModel>(world, config.rig);
  }
  return std::make_unique<BodyModel>(world, config.body);
}

}  // namespace mite::scenarios
