#pragma once
// The robot's own state estimate between task results: strapdown IMU propagation
// (navigate::propagate, the dead reckoning visual odometry already uses for its scale) corrected
// by pose measurements (a visual-odometry result) that arrive late. A measurement taken at
// `measured_at` and delivered now resets the state at `measured_at` to the measured pose, nudges
// the velocity by the position innovation, and replays the buffered IMU samples taken since, so
// the estimate is "the newest measurement propagated by the IMU to now" (latency is causal).
//
// Plain data in and out, no event queue, no prices: every call returns its op counts.
//
// Counting rule (fp32 MACs; what the arithmetic below does, counted by hand):
//   - one IMU interval propagated (a new sample, a replayed one, or the part of a sample up to a
//     measurement's time): navigate::kInertialMacsPerSample MACs;
//   - a correction: kCorrectionMacs MACs (velocity += gain / dt x innovation, 3 axes) and
//     kCorrectionElementwiseOps element-wise ops (innovation: 3 subtractions; gain / dt: 1
//     division), the comparisons of the binary search for the measurement's place in the buffer
//     (counted as made), plus one propagated interval per IMU interval re-integrated: the part
//     of the sample that straddles measured_at (split in two), then every later sample.
//   A measurement the estimator drops (too old, stale) costs only its search comparisons.
//   - a displacement: the estimate at its first time as state_at counts it, kDisplacementMacs
//     MACs (the translation rotated by the attitude: a quaternion rotation, 15 multiply-adds, and
//     the 3-term sum), then the correction at its second time.
//   - a height reading: kHeightMacs MACs and kHeightElementwiseOps element-wise ops (innovation:
//     1 subtraction; gain / interval: 1 division), again whenever a correction replays it.
//
// Two kinds of pose measurement. An absolute pose (correct) resets the position and the attitude
// to the measured ones. A displacement (correct_displacement: the body's motion between two
// measurement times, in the body frame at the first, as the difference of two consecutive VO
// poses) is anchored to the estimate: the measured position is the estimate at the first time
// plus the motion's translation rotated by the estimated attitude then, and the attitude stays the
// gyroscope's integration. Why displacements: a monocular VO chains its frame-to-frame rotations,
// so its absolute attitude drifts (on the quadrotor mission it was 20 degrees off after a fast yaw
// turn, where a MEMS gyroscope's bias walk moves the integrated attitude about 0.2 degrees in a
// minute), and its absolute position is the sum of its displacements rotated by that attitude. The
// propagation rotates the accelerometer's specific force (about g along the body's z) into the
// world with the estimated attitude, so an attitude off by e makes a horizontal acceleration error
// of g sin e and a vertical one of g (1 - cos e): with VO's attitude the quadrotor flew away.
//
// Height readings (an altimeter's, correct_height) are absolute: they pull the estimate's height
// and vertical velocity towards the reading (an alpha-beta filter: z += height_gain x r,
// v_z += height_velocity_gain / interval x r, r the innovation, interval the time since the
// previous reading). Once the estimator has taken one, pose corrections set only the horizontal
// position and the attitude (a monocular pose's height drifts; the altimeter's does not), and a
// correction's replay applies each buffered reading again after its sample.
//
// Deterministic handling of awkward measurements (counted in drops()):
//   - older than the buffer (measured before its oldest state, about buffer_s before the newest
//     sample): dropped, the estimate is unchanged;
//   - out of order (measured at or before the last measurement applied): dropped, the estimate is
//     unchanged; the newer one already reset the state after its time, and applying an older one
//     and replaying would undo it;
//   - newer than the newest IMU sample: the state is propagated to measured_at with the newest
//     sample's readings held (the IMU's zero-order hold), then reset; the estimate's time becomes
//     measured_at and the next sample propagates from there.
// An IMU sample at or before the estimate's time changes nothing and is not kept (0 ops).
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "autonomy/navigate/inertial_odometry.hpp"
#include "sim/op_counts.hpp"
#include "sim/problems.hpp"
#include "sim/time.hpp"

namespace mite::estimate {

inline constexpr std::int64_t kCorrectionMacs = 3;
inline constexpr std::int64_t kCorrectionElementwiseOps = 4;
inline constexpr std::int64_t kHeightMacs = 2;
inline constexpr std::int64_t kDisplacementMacs = 18;
inline constexpr std::int64_t kHeightElementwiseOps = 2;

struct EstimatorParams {
  double buffer_s = 5.0;       // IMU history kept for replay; (0, 3600] s
  double velocity_gain = 0.5;  // share of innovation / (time since the previous correction) added to the velocity; [0, 1]
  double height_gain = 0.2;            // share of a height reading's innovation taken into the height; [0, 1]
  double height_velocity_gain = 0.02;  // share of innovation / (time since the previous reading) added to v_z; [0, 1]
  sim::Problems validate() const;  // fields buffer_s, velocity_gain, height_gain, height_velocity_gain
};

struct EstimatedState {
  sim::Time time = 0;
  Eigen::Vector3d position_m{0, 0, 0}, velocity_m_s{0, 0, 0};  // world frame
  Eigen::Quaterniond world_from_body = Eigen::Quaterniond::Identity();
};

// The estimate at a past time as the estimator knows it now, and what finding it cost.
struct StateAt {
  std::optional<EstimatedState> state;  // none before the buffer's oldest state
  sim::OpCounts ops;
};

// Why measurements were dropped, so far.
struct EstimatorDrops {
  std::int64_t too_old = 0;
  std::int64_t out_of_order = 0;
};

class StateEstimator {
 public:
  // Throws std::invalid_argument with the problems of params.validate().
  StateEstimator(const EstimatedState& start, const EstimatorParams&);
  // IMU propagation to the sample's time; the sample is kept for replay.
  sim::OpCounts add_imu(const navigate::InertialSample&, const Eigen::Vector3d& gravity_m_s2);
  // A pose of the body measured at `measured_at` (world from body) that arrives now: the state
  // at measured_at becomes the measurement (velocity corrected by velocity_gain from the
  // position innovation), and the samples after measured_at are replayed to the newest one.
  sim::OpCounts correct(sim::Time measured_at, const Eigen::Isometry3d& world_from_body);
  // The body's motion from `from` to `to` (body_from_body: the pose at `to` in the body frame at
  // `from`), measured and arriving now: corrected as a pose at `to` whose position is the estimate
  // at `from` plus the motion's translation in the estimated attitude at `from`, and whose attitude
  // is the propagated one. Dropped (too_old) when `from` lies before the buffer.
  sim::OpCounts correct_displacement(sim::Time from, sim::Time to, const Eigen::Isometry3d& body_from_body);
  // A height of the body above the floor (world z) read at `measured_at`, at or after the newest
  // IMU sample: taken into the newest state, and kept with the newest sample for replay.
  sim::OpCounts correct_height(sim::Time measured_at, double height_m);
  const EstimatedState& current() const;
  // The estimate at `t`, with every correction since replayed into it: the buffered state at or
  // before t propagated over the part of the next sample up to t (past the newest sample, its
  // readings held). Counted as a correction's prior is: the binary search's comparisons and at
  // most one propagated interval.
  StateAt state_at(sim::Time t) const;

  const EstimatorParams& params() const { return params_; }
  const EstimatorDrops& drops() const { return drops_; }
  std::int64_t corrections() const { return corrections_; }
  std::int64_t height_readings() const { return height_readings_; }
  std::size_t buffered_samples() const { return entries_.size(); }

 private:
  struct HeightReading {
    double height_m = 0;
    double interval_s = 0;  // since the previous reading (0: the first, no velocity correction)
  };
  struct Entry {
    navigate::InertialSample sample;
    Eigen::Vector3d gravity_m_s2;
    navigate::InertialState after;  // the estimate once this sample (and its height reading) was taken in
    std::vector<HeightReading> heights;  // readings taken after this sample, before the next
  };
  // The reset at measured_at to `position` and, when given, `attitude`; then the replay.
  sim::OpCounts apply_fix(sim::Time measured_at, const Eigen::Vector3d& position, const std::optional<Eigen::Quaterniond>& attitude,
                          sim::OpCounts ops);
  void apply_height(navigate::InertialState& state, const HeightReading& reading, sim::OpCounts& ops) const;
  // The index of the first buffered sample taken after t (binary search, comparisons counted),
  // and the state at t from the one before it.
  std::size_t first_sample_after(sim::Time t, sim::OpCounts& ops) const;
  navigate::InertialState state_before(sim::Time t, std::size_t first_after, sim::OpCounts& ops) const;
  void trim();
  void publish(const navigate::InertialState& state);

  EstimatorParams params_;
  navigate::InertialState anchor_;         // the state just before the oldest buffered sample
  std::optional<navigate::InertialState> last_fix_;  // the state the last correction set
  sim::Time previous_fix_time_;            // of the last correction (the start before any)
  std::deque<Entry> entries_;              // in time order
  navigate::InertialState newest_;         // the estimate, as navigate's state
  EstimatedState current_;
  EstimatorDrops drops_;
  std::int64_t corrections_ = 0;
  std::int64_t height_readings_ = 0;
  std::optional<sim::Time> previous_height_time_;
};

}  // namespace mite::estimate
