#include "scenarios/run/robot_model.hpp"

#include <variant>

namespace mite::scenarios {
namespace {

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

class WalkerModel final : public RobotModel {
 public:
  WalkerModel(sim::World& world, const robots::WalkerParams& params) : walker_(world, params) {}
  sim::BodyIndex body() const override { return walker_.chassis(); }
  void apply_controls(sim::Time t) override { walker_.apply_controls(t); }
  void after_step() override { walker_.after_step(); }
  std::vector<robots::ActuatorWork> actuator_work() const override { return walker_.actuator_work(); }
  void disable() override { walker_.disable(); }

 private:
  robots::Walker walker_;
};

class QuadrotorModel final : public RobotModel {
 public:
  QuadrotorModel(sim::World& world, const QuadrotorConfig& config) : quadrotor_(world, config.params) {
    quadrotor_.command(config.command);
  }
  sim::BodyIndex body() const override { return quadrotor_.body(); }
  void apply_controls(sim::Time t) override { quadrotor_.apply_controls(t); }
  void after_step() override { quadrotor_.after_step(); }
  std::vector<robots::ActuatorWork> actuator_work() const override { return quadrotor_.actuator_work(); }
  void disable() override { quadrotor_.disable(); }

 private:
  robots::Quadrotor quadrotor_;
};

class RigModel final : public RobotModel {
 public:
  RigModel(sim::World& world, const robots::RigParams& params) : rig_(world, params) {}
  sim::BodyIndex body() const override { return rig_.body(); }
  void apply_controls(sim::Time t) override { rig_.apply_controls(t); }
  void after_step() override {}
  std::vector<robots::ActuatorWork> actuator_work() const override { return {}; }
  void disable() override { rig_.disable(); }

 private:
  robots::Rig rig_;
};

}  // namespace

std::unique_ptr<RobotModel> make_robot_model(sim::World& world, const RobotConfig& config) {
  if (config.kind == "walker") return std::make_unique<WalkerModel>(world, config.walker);
  if (config.kind == "quadrotor") return std::make_unique<QuadrotorModel>(world, config.quadrotor);
  if (config.kind == "rig") return std::make_unique<RigModel>(world, config.rig);
  return std::make_unique<BodyModel>(world, config.body);
}

}  // namespace mite::scenarios
