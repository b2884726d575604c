// The mission task (docs/MISSION.md): the closed loop of a search. Between its runs it keeps the
// robot's state estimate (IMU propagation corrected by each visual-odometry pose when the
// placement delivers it) and feeds it to the robot's controllers. Every control period it reads
// that estimate, marks the camera's footprint in its coverage map, turns the classifier answers
// delivered since into card sightings, reacts to bumps, picks a frontier goal and a path around
// what it knows of the map, turns home when every target is found or its battery says so, and
// commands the robot. The mission ends at home, at depletion or at the run's end.
//
// Counting rule: the estimator's op counts (autonomy/estimate) since the last period plus the
// counts of every explore:: call of the period (coverage, card fixes, the finder, the planner,
// the frontier search, the return rule), charged as one on-board invocation per period; the
// command is applied when that computation is done (its result's delivery). The mission keeps
// and charges its own estimator (a robot without a mission has the estimator task kind,
// tasks/estimator.cpp) because the decisions read it on the same processor each period.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "autonomy/explore/card_locator.hpp"
#include "autonomy/explore/coverage.hpp"
#include "autonomy/explore/energy_return.hpp"
#include "autonomy/explore/frontier.hpp"
#include "autonomy/explore/planner.hpp"
#include "scenarios/tasks/mission_estimate.hpp"
#include "scenarios/tasks/mission_geometry.hpp"
#include "scenarios/tasks/mission_report.hpp"
#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {
namespace {

enum class Phase { search, returning, ended };

// A back-off after a bump lasts at most this long before the robot plans again.
constexpr sim::Time kBackOffTimeout = 2 * sim::kSecond;
// A robot on its way that has not moved this far (by its estimate) for this long is stuck
// against something (a robot pressed against an obstacle makes one bump, not one per period):
// it backs off as after a bump.
constexpr double kStuckDistanceM = 0.01;
constexpr sim::Time kStuckTimeout = 3 * sim::kSecond;
// The frontier goal is chosen again at least this often (the map keeps changing under it).
constexpr int kReplanPeriods = 10;
// Per classifier answer: 4 comparisons (box against the image border) + 2 (the fix's range,
// inside the arena as one vector test each side), counted whether or not it is kept.
constexpr std::int64_t kSightingFilterComparisons = 6;
// An inspection gives up after this long, and dwells this many periods once there.
constexpr sim::Time kInspectionTimeout = 15 * sim::kSecond;
constexpr int kInspectionDwellPeriods = 15;
class MissionTask : public Task {
 public:
  explicit MissionTask(const TaskConfig& config)
      : m_(std::any_cast<const MissionConfig&>(config.settings)), map_(explore::make_grid(grid_spec(m_))) {
    log_.task = config.name;
    log_.true_coverage = map_;
    explore::mark_known_obstacles(log_.true_coverage, obstacle_footprints(m_.obstacles), 0.0);  // scoring: the arena's free floor
    if (m_.map == MapMode::known) ops_ += explore::mark_known_obstacles(map_, obstacle_footprints(m_.obstacles), m_.clearance_m);
    target_found_.assign(m_.targets.size(), false);
    frontier_.min_cluster_cells = m_.min_cluster_cells;
    frontier_.min_goal_distance_m = m_.min_goal_distance_m;
    frontier_.planner.clearance_m = m_.clearance_m;
  }

  void on_imu(TaskContext& c, const robots::ImuSample& s, const Eigen::Vector3d& gravity) override {
    start(c);
    if (phase_ == Phase::ended || !estimate_.estimating()) return;
    ops_ += estimate_.add_imu(s, gravity);
    c.set_feedback(feedback(c));
  }

  void on_altimeter(TaskContext& c, const robots::AltimeterReading& reading) override {
    if (phase_ == Phase::ended || !estimate_.estimating()) return;
    ops_ += estimate_.add_altimeter(reading);
    c.set_feedback(feedback(c));
  }

  void on_pose(TaskContext& c, sim::Time measured_at, const Eigen::Isometry3d& world_from_body, bool updated) override {
    if (phase_ == Phase::ended || !estimate_.estimating()) return;
    ops_ += estimate_.add_pose(measured_at, world_from_body, updated);
    c.set_feedback(feedback(c));
  }

  // The estimate at t with the corrections since replayed (a ground robot's held to the floor).
  estimate::StateAt estimate_at(sim::Time t) const override {
    if (phase_ == Phase::ended) return {};
    return estimate_.replayed_at(t);
  }

  void on_answer(TaskContext&, const ClassAnswer& answer) override {
    if (phase_ != Phase::ended) answers_.push_back(answer);
  }

  // A teammate's find, taken on trust (the robot cannot tell a false one without going to look):
  // it counts the target as found and stops searching for it. The report scores it against the
  // truth apart from the robot's own finds (docs/MISSION.md, "A swarm"). A robot whose mission
  // has ended still receives (and pays for) the broadcast: its report lists the card too.
  bool takes_shared_cards() const override { return true; }
  void on_shared_card(TaskContext& c, const SharedCard& card) override {
    log_.received.push_back({card.from, card.class_id, card.found_at, c.now(), card.position_m});
    for (std::size_t i = 0; i < m_.targets.size(); ++i)
      if (m_.targets[i] == card.class_id) target_found_[i] = true;
    c.record("received", {static_cast<double>(card.class_id), card.position_m.x(), card.position_m.y()});
  }

  void run(TaskContext& c) override {
    start(c);
    if (phase_ == Phase::ended) return;
    ++log_.control_steps;
    const estimate::EstimatedState state = feedback(c);
    const Eigen::Vector2d here = state.position_m.head<2>();
    const sim::BodyState truth = c.body_state();
    const Eigen::Vector2d true_here = truth.pose.position.head<2>();
    if (!log_.estimated_path.empty()) {
      log_.estimated_distance_m += (here - log_.estimated_path.back()).norm();
      log_.distance_m += (true_here - log_.true_path.back()).norm();
    }
    log_.estimated_path.push_back(here);
    log_.true_path.push_back(true_here);

    const Eigen::Isometry3d body = world_from_body(state);
    ops_ += explore::mark_seen(map_, world_from_optical(body, c.camera_mount()), ground_camera(m_));
    explore::mark_seen(log_.true_coverage, world_from_optical(world_from_body(true_state(truth)), c.camera_mount()),
                       ground_camera(m_));  // scoring, not the robot's work
    take_answers();
    handle_bumps(c, here, state);
    decide(c, here);
  }

  nlohmann::json report(TaskOutputs&) const override {
    MissionLog log = log_;
    if (phase_ != Phase::ended && context_) close_log(*context_, log, context_->depleted_at() ? "depleted" : "duration");
    return mission_json(m_, log);
  }

 private:
  void start(TaskContext& c) {
    if (context_) return;
    context_ = &c;
    estimate_.start(c.body_state());
  }

  // The state the controllers act on (the robot's controllers read the true state at every step
  // when no feedback is set).
  estimate::EstimatedState feedback(const TaskContext& c) const { return estimate_.feedback(c.body_state()); }

  void take_answers() {
    const estimate::EstimatedState now = feedback(*context_);
    for (const ClassAnswer& a : answers_) {
      // A card cut by the image's border shows less than its width: its distance would be wrong.
      ops_.comparisons += kSightingFilterComparisons;
      if (a.u_min <= 0 || a.v_min <= 0 || a.u_max >= m_.camera_width - 1 || a.v_max >= m_.camera_height - 1) continue;
      const estimate::EstimatedState then = estimate_.kept_at(a.frame_time, now);
      const explore::CardFix fix = explore::locate_card(ground_camera(m_), world_from_optical(world_from_body(then), context_->camera_mount()),
                                                        explore::PixelBox{a.u_min, a.v_min, a.u_max, a.v_max}, m_.card_width_m,
                                                        m_.card_height_m);
      ops_ += fix.ops;
      // A card partly hidden looks smaller, hence farther: a fix beyond the camera's mapping
      // range or outside the arena is not trusted.
      const Eigen::Vector2d at = fix.position_m.head<2>();
      if (fix.distance_m > m_.camera_range_m || (at.array() < m_.arena_min_m.array()).any() || (at.array() > m_.arena_max_m.array()).any())
        continue;
      consider_inspection(then.position_m.head<2>(), at);
      const explore::FinderStep step = explore::add_sighting(
          finder_, explore::Sighting{a.frame_time, a.class_id, a.confidence, fix.position_m},
          explore::FinderParams{m_.frames_to_confirm, m_.min_confidence, m_.merge_radius_m});
      ops_ += step.ops;
      if (!step.newly_found) continue;
      log_.found.push_back(*step.newly_found);
      context_->record("found", {static_cast<double>(step.newly_found->class_id), step.newly_found->position_m.x(),
                                 step.newly_found->position_m.y()});
      for (std::size_t i = 0; i < m_.targets.size(); ++i)
        if (m_.targets[i] == step.newly_found->class_id) target_found_[i] = true;
      if (m_.share_finds)
        context_->share_card({context_->robot_name(), step.newly_found->time, step.newly_found->class_id, step.newly_found->position_m});
    }
    answers_.clear();
  }

  // A new contact: mark the map ahead blocked (map "bump") and back off along the heading.
  void handle_bumps(TaskContext& c, const Eigen::Vector2d& here, const estimate::EstimatedState& state) {
    const std::int64_t bumps = c.bumps();
    if (!stuck_anchor_ || (here - *stuck_anchor_).norm() > kStuckDistanceM || path_.empty()) {
      stuck_anchor_ = here;
      stuck_since_ = c.now();
    }
    const bool stuck = c.now() - stuck_since_ >= kStuckTimeout;
    ops_.comparisons += 2;  // the stuck test: the distance moved, the time since
    const bool bumped = bumps > log_.collisions;
    if (!bumped && !stuck) return;
    log_.collisions = bumps;
    stuck_since_ = c.now();
    const double yaw = ground_yaw(state.world_from_body);
    const Eigen::Vector2d ahead(std::cos(yaw), std::sin(yaw));
    if (m_.map == MapMode::bump) ops_ += explore::mark_blocked(map_, here + ahead * m_.bump_radius_m, m_.bump_radius_m);
    back_off_goal_ = here - ahead * m_.back_off_m;
    back_off_until_ = c.now() + kBackOffTimeout;
    path_.clear();
    c.record(bumped ? "bump" : "stuck", {here.x(), here.y()});
  }

  void decide(TaskContext& c, const Eigen::Vector2d& here) {
    const bool all_found = std::all_of(target_found_.begin(), target_found_.end(), [](bool f) { return f; });
    const explore::PlanResult home = explore::plan_path(map_, here, m_.home_m, frontier_.planner);
    ops_ += home.ops;
    if (phase_ == Phase::search) {
      if (all_found) begin_return(c, "all targets found");
      const double left = c.battery_left_j();
      const std::vector<double> spent = c.energy_spent_by_category_j();
      const double distance_home = home.path.found ? home.path.length_m : (m_.home_m - here).norm();
      ops_ += explore::kShouldReturnOps;
      if (phase_ == Phase::search &&
          explore::should_return(distance_home, {std::accumulate(spent.begin(), spent.end(), 0.0), log_.estimated_distance_m},
                                 left, {m_.return_margin, m_.min_energy_per_m_j})) {
        begin_return(c, "battery");
        log_.battery_low_at_m = c.body_state().pose.position.head<2>();
      }
    }
    if (phase_ == Phase::returning && (here - m_.home_m).norm() <= m_.home_tolerance_m) {
      end(c, "home");
      return;
    }
    MotionCommand command;
    command.speed_m_s = m_.speed_m_s;
    if (back_off_goal_ && c.now() < back_off_until_ && (here - *back_off_goal_).norm() > m_.goal_tolerance_m) {
      command.hold = false;
      command.goal_m = *back_off_goal_;
      command.yaw_rad = std::nullopt;
      send(c, command);
      return;
    }
    back_off_goal_.reset();
    if (phase_ == Phase::search && inspection_ && inspect(c, here, command)) return;
    if (phase_ == Phase::returning) {
      path_ = home.path.found ? home.path.waypoints_m : std::vector<Eigen::Vector2d>{m_.home_m};
    } else if (path_.empty() || ++periods_since_plan_ >= kReplanPeriods) {
      const explore::GoalResult goal = frontier_goal(here);
      ops_ += goal.ops;
      ++log_.replans;
      periods_since_plan_ = 0;
      if (!goal.goal_m) {
        begin_return(c, "explored");
        path_ = home.path.found ? home.path.waypoints_m : std::vector<Eigen::Vector2d>{m_.home_m};
      } else {
        path_ = goal.path.found ? goal.path.waypoints_m : std::vector<Eigen::Vector2d>{*goal.goal_m};
      }
    }
    while (path_.size() > 1 && (path_.front() - here).norm() <= m_.goal_tolerance_m) path_.erase(path_.begin());
    if (phase_ == Phase::search && path_.size() == 1 && (path_.front() - here).norm() <= m_.goal_tolerance_m) path_.clear();
    if (!path_.empty()) {
      command.hold = false;
      command.goal_m = path_.front();
    }
    send(c, command);
  }

  // A card-like sighting not near a confirmed card or one looked at already: go and look at it
  // from inspect_m in front, facing it, so that the classifier sees it large and square on.
  void consider_inspection(const Eigen::Vector2d& robot, const Eigen::Vector2d& card) {
    if (m_.inspect_m <= 0 || inspection_ || phase_ != Phase::search) return;
    const auto near = [&](const Eigen::Vector2d& p) { return (p - card).norm() <= m_.merge_radius_m; };
    if (std::any_of(inspected_.begin(), inspected_.end(), near)) return;
    for (const auto& f : finder_.found)
      if (near(f.position_m.head<2>())) return;
    const Eigen::Vector2d away = robot - card;
    if (away.norm() < 1e-6) return;
    const Eigen::Vector2d standoff = card + away.normalized() * m_.inspect_m;
    const explore::PlanResult plan = explore::plan_path(map_, robot, standoff, frontier_.planner);
    ops_ += plan.ops;
    if (!plan.path.found) {
      inspected_.push_back(card);  // no way there: not again
      return;
    }
    inspection_ = Inspection{card, context_->now() + kInspectionTimeout, kInspectionDwellPeriods};
    path_ = plan.path.waypoints_m;
  }

  // Follows the path to the inspection point facing the card, then dwells there; true while it
  // commands the robot.
  bool inspect(TaskContext& c, const Eigen::Vector2d& here, MotionCommand& command) {
    Inspection& in = *inspection_;
    const bool arrived = path_.size() <= 1 && (path_.empty() || (path_.front() - here).norm() <= m_.goal_tolerance_m);
    if (c.now() > in.until || (arrived && --in.dwell_periods <= 0)) {
      inspected_.push_back(in.card);
      inspection_.reset();
      path_.clear();
      return false;
    }
    while (path_.size() > 1 && (path_.front() - here).norm() <= m_.goal_tolerance_m) path_.erase(path_.begin());
    command.hold = false;
    command.goal_m = path_.empty() ? here : path_.front();
    const Eigen::Vector2d to_card = in.card - here;
    command.yaw_rad = std::atan2(to_card.y(), to_card.x());
    send(c, command);
    return true;
  }

  // The nearest frontier in the robot's own strip of the arena (the others' strips are taken
  // as seen), or anywhere once its strip has none. Counting: one elementwise op per cell masked.
  explore::GoalResult frontier_goal(const Eigen::Vector2d& here) {
    if (m_.sectors > 1) {
      explore::GridMap own = map_;
      const double width = (m_.arena_max_m.x() - m_.arena_min_m.x()) / m_.sectors;
      const double lo = m_.arena_min_m.x() + width * m_.sector, hi = lo + width;
      for (int row = 0; row < own.rows; ++row)
        for (int col = 0; col < own.cols; ++col) {
          const double x = explore::cell_centre(own, {col, row}).x();
          if (x < lo || x >= hi) own.seen[static_cast<std::size_t>(row * own.cols + col)] = 1;
        }
      ops_.elementwise_ops += static_cast<std::int64_t>(own.cells.size());
      explore::GoalResult goal = explore::next_frontier_goal(own, here, frontier_);
      if (goal.goal_m) return goal;  // its counts are added by the caller
      ops_ += goal.ops;               // the search that found none in the strip
    }
    return explore::next_frontier_goal(map_, here, frontier_);
  }

  // This period's decision is charged as one on-board computation; the robot acts on it when
  // the computation is done.
  void send(TaskContext& c, const MotionCommand& command) {
    energy::TaskWork work;
    work.compute = ops_;
    ops_ = {};
    TaskContext* on = &c;
    c.invoke(work, [on, command](energy::Placement, sim::Time, bool delivered) {
      if (delivered) on->command(command);
    });
  }

  void begin_return(TaskContext& c, const char* reason) {
    if (phase_ != Phase::search) return;
    phase_ = Phase::returning;
    log_.return_reason = reason;
    log_.return_at = c.now();
    path_.clear();
    c.record("return", {sim::to_seconds(c.now())});
  }

  void end(TaskContext& c, const char* reason) {
    phase_ = Phase::ended;
    close_log(c, log_, reason);
    MotionCommand hold;
    c.command(hold);
    c.record("mission_end", {sim::to_seconds(c.now())});
    c.done();
  }

  void close_log(const TaskContext& c, MissionLog& log, const char* reason) const {
    log.end_reason = reason;
    log.ended_at = c.depleted_at() && std::string(reason) == "depleted" ? *c.depleted_at() : c.now();
    log.final_localisation_error_m = (feedback(c).position_m - c.body_state().pose.position).norm();
    log.energy_by_category_j = c.energy_spent_by_category_j();
    const double left = c.battery_left_j();
    log.battery_limited = std::isfinite(left);
    log.battery_left_j = log.battery_limited ? left : 0.0;
    log.estimated_coverage = explore::coverage_fraction(map_);
  }

  const MissionConfig& m_;
  explore::GridMap map_;  // the robot's own: estimated coverage, known or bumped obstacles
  explore::FrontierParams frontier_;
  explore::FinderState finder_;
  std::vector<bool> target_found_;
  MissionEstimate estimate_{m_.estimator};
  std::vector<ClassAnswer> answers_;              // delivered since the last period
  std::vector<Eigen::Vector2d> path_;             // the waypoints still ahead
  std::optional<Eigen::Vector2d> back_off_goal_;
  struct Inspection {
    Eigen::Vector2d card;
    sim::Time until = 0;
    int dwell_periods = 0;
  };
  std::optional<Inspection> inspection_;    // a sighting being looked at
  std::vector<Eigen::Vector2d> inspected_;  // sightings looked at (or out of reach)
  sim::Time back_off_until_ = 0;
  std::optional<Eigen::Vector2d> stuck_anchor_;  // where the robot was when it last moved (its estimate)
  sim::Time stuck_since_ = 0;
  int periods_since_plan_ = 0;
  Phase phase_ = Phase::search;
  sim::OpCounts ops_;  // counted since the last charge
  TaskContext* context_ = nullptr;
  MissionLog log_;
};

void read_mission_task(ObjectReader& task, TaskReadContext& c, TaskConfig& config) { config.settings = read_mission(task, c); }

}  // namespace

TaskKind task_kind_mission() {
  return {.name = "mission", .trigger = TaskTrigger::period, .report_section = "mission", .needs_labels = false,
          .stage = std::nullopt, .read = read_mission_task, .make = make_task<MissionTask>, .link = link_mission,
          .ends_run = true};
}

}  // namespace mite::scenarios
