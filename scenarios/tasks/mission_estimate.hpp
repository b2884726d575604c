#pragma once
// What the mission task knows of where its robot is (docs/MISSION.md): the state estimator fed
// with the robot's IMU samples, altimeter readings and delivered VO poses, as the mission's
// configuration says (absolute poses or displacements, a ground robot held to the floor), and
// the estimate after each IMU sample, kept buffer_s long for the cards seen in earlier frames.
// With state_source "truth" it keeps no estimator and the feedback is the true state.
// Each add_* returns the operations it took; the mission task charges them with its period.
#include <deque>
#include <optional>
#include <utility>

#include <Eigen/Geometry>

#include "autonomy/estimate/state_estimator.hpp"
#include "robots/altimeter.hpp"
#include "robots/imu.hpp"
#include "scenarios/tasks/mission_config.hpp"
#include "sim/world.hpp"
#include "sim/op_counts.hpp"
#include "sim/time.hpp"

namespace mite::scenarios {

estimate::EstimatedState true_state(const sim::BodyState& s);

class MissionEstimate {
 public:
  explicit MissionEstimate(const EstimatorSettings& settings) : m_(settings) {}

  // The robot knows where it starts: the estimate begins at its true state then.
  void start(const sim::BodyState& truth);
  bool estimating() const { return estimator_.has_value(); }

  sim::OpCounts add_imu(const robots::ImuSample& sample, const Eigen::Vector3d& gravity_m_s2);
  // The altimeter's range along the body's -z axis, turned into the height above the floor with
  // the estimated attitude. A reading out of range corrects nothing.
  sim::OpCounts add_altimeter(const robots::AltimeterReading& reading);
  // A VO pose VO did not update (`updated` false) corrects nothing as a displacement.
  sim::OpCounts add_pose(sim::Time measured_at, const Eigen::Isometry3d& world_from_body, bool updated);

  // The state the controllers act on: the estimate, or (state_source "truth") `truth`.
  estimate::EstimatedState feedback(const sim::BodyState& truth) const;
  // The estimate at t with the corrections since replayed (none without an estimator).
  estimate::StateAt replayed_at(sim::Time t) const;
  // The estimate kept at (or just before) t, `fallback` when t is older than the buffer.
  estimate::EstimatedState kept_at(sim::Time t, const estimate::EstimatedState& fallback) const;

 private:
  estimate::EstimatedState estimated() const;

  EstimatorSettings m_;
  std::optional<estimate::StateEstimator> estimator_;
  std::optional<std::pair<sim::Time, Eigen::Isometry3d>> previous_pose_;  // the last delivered VO pose (poses "displacement")
  std::deque<estimate::EstimatedState> history_;  // the estimate after each IMU sample, buffer_s long
  double floor_height_m_ = 0;                     // a ground robot's height at the start
};

}  // namespace mite::scenarios
