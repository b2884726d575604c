#pragma once
// A millimetre-scale legged walker of the HAMR class (Harvard Ambulatory MicroRobot; HAMR-VI:
// 45 mm, 1.43 g, two actuated degrees of freedom per leg, Jayaram et al. ICRA 2020): a box
// chassis and `legs` legs, each a hip link and a leg capsule on two hinges: `swing` (fore/aft,
// about the chassis' lateral axis) and `lift` (splay outwards, about its long axis), the two
// degrees of freedom per leg of HAMR's transmissions. Every hinge has an ODE position-controlled
// motor: commanded velocity = gain * (target - angle), at most `motor_max_torque_nm`.
//
// Units are SI in the world: at this scale (grams, millimetres, 1 ms steps) ODE's double
// precision solver is stable without rescaling, but its iterative solver must converge: with
// fewer than kWalkerMinSolverIterations iterations the joints chatter and the measured work
// comes out ~50 % high (measurements in docs/ROBOTS.md), so the walker refuses such a world.
//
// Conventions: the chassis' +x is forward, +y left, +z up. Leg 2k is the left leg of pair k and
// leg 2k+1 the right one, pairs numbered front to back. A positive swing angle moves the foot
// forward; a positive lift angle splays the foot outwards (and so raises it).
//
// Driving: before each physics step the runner calls apply_controls(now); after it,
// after_step() reads the joint torques of the step and adds the mechanical work.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robots/actuator_work.hpp"
#include "robots/oscillator.hpp"
#include "sim/problems.hpp"
#include "sim/world.hpp"

struct dxJoint;

namespace mite::robots {

inline constexpr int kWalkerMinSolverIterations = 50;

struct LegGait {
  Oscillator swing;
  Oscillator lift;
};

// A trot: diagonal legs in phase, neighbours half a cycle apart; lift leads swing by a quarter
// cycle so each foot is lowest (in stance) while it moves backwards. Lift is offset by its
// amplitude so it never crosses zero (a negative splay would raise the foot a second time).
std::vector<LegGait> trot_gait(int legs, double frequency_hz, double swing_amplitude_rad, double lift_amplitude_rad);

struct WalkerParams {
  std::string name = "walker";
  int legs = 4;                       // even, in [4, 8]
  double body_length_m = 0.045;       // HAMR-VI: 45 mm
  double body_width_m = 0.020;        // assumption
  double body_height_m = 0.005;       // assumption
  // Masses add up to HAMR-VI's 1.43 g. The hips carry the actuator and transmission share
  // (assumption): with light hips ODE's iterative solver cannot hold the joints (ROBOTS.md).
  double body_mass_kg = 0.00063;
  double hip_radius_m = 0.001;        // assumption
  double hip_mass_kg = 0.00015;       // assumption
  double leg_length_m = 0.010;        // hip centre to foot tip; assumption
  double leg_radius_m = 0.0005;       // assumption
  double leg_mass_kg = 0.00005;       // assumption
  double foot_friction = 0.6;         // assumption (paper card)
  double motor_gain_per_s = 300.0;    // commanded rate per rad of error
  double motor_max_torque_nm = 2e-4;  // assumption: 3x the torque the stance legs need
  Eigen::Vector2d start_xy_m = Eigen::Vector2d::Zero();
  double start_yaw_rad = 0.0;
  double drop_height_m = 0.0002;      // feet start this far above the ground
  std::vector<LegGait> gait = trot_gait(4, 10.0, 0.3, 0.25);  // one per leg

  sim::Problems validate() const;
};

// Chassis centre height with the legs vertical and the feet on the ground.
double standing_height_m(const WalkerParams& params);

struct JointReading {
  double angle_rad = 0.0;
  double rate_rad_s = 0.0;
  double torque_nm = 0.0;  // motor torque about the hinge axis during the last step
};

struct LegReading {
  JointReading swing;
  JointReading lift;
};

class Walker {
 public:
  // Adds the walker's bodies and joints to `world`, which must outlive it. Throws
  // std::invalid_argument with the problems of params.validate(), if the motor gain times the
  // world's dt exceeds 1 (the position loop would overshoot every step), or if the world's
  // solver_iterations is below kWalkerMinSolverIterations.
  Walker(sim::World& world, const WalkerParams& params);
  ~Walker();
  Walker(const Walker&) = delete;
  Walker& operator=(const Walker&) = delete;

  // Joint targets of the gait at `now` (unless overridden by set_joint_targets), sent to the
  // motors. No effect once disabled.
  void apply_controls(sim::Time now);
  // Direct joint commands (swing, lift per leg, radians) replacing the gait until
  // clear_joint_targets(). Throws std::invalid_argument for a wrong count or non-finite angle.
  void set_joint_targets(const std::vector<Eigen::Vector2d>& swing_lift_rad);
  void clear_joint_targets();
  void set_gait(const std::vector<LegGait>& gait);  // same validation as the params

  // Reads the torques of the step just taken and adds |torque x rate| x dt to every actuator.
  void after_step();

  // Actuators off: motors limp (no torque), no more work is done. Permanent.
  void disable();
  bool disabled() const { return disabled_; }

  const WalkerParams& params() const { return params_; }
  sim::BodyIndex chassis() const { return chassis_; }
  // Every body of the walker: the chassis, then each leg's hip and leg link.
  const std::vector<sim::BodyIndex>& bodies() const { return bodies_; }
  sim::BodyState chassis_state() const;
  std::vector<LegReading> legs() const;
  // Components "leg<i>/swing" and "leg<i>/lift", in leg order.
  std::vector<ActuatorWork> actuator_work() const;
  double total_work_j() const;

 private:
  struct Feedback;  // ODE's dJointFeedback, which ODE writes during each step
  struct Joint {
    dxJoint* hinge = nullptr;
    std::unique_ptr<Feedback> feedback;
    double torque_nm = 0.0;
    double work_j = 0.0;
  };
  double motor_torque(const Joint& joint) const;
  void command(Joint& joint, double target_rad);

  sim::World& world_;
  WalkerParams params_;
  sim::BodyIndex chassis_;
  std::vector<sim::BodyIndex> bodies_;
  std::vector<Joint> joints_;  // swing then lift of leg 0, then leg 1, ...
  std::optional<std::vector<Eigen::Vector2d>> direct_targets_;
  bool disabled_ = false;
};

}  // namespace mite::robots
