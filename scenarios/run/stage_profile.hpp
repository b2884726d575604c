#pragma once
// Where a run's wall-clock time goes, stage by stage (`mite run --profile`), without an
// external profiler. Opt-in: without it no clock is read. Wall time is the machine's, never the
// simulation's: it enters neither the trace nor its hash, only report.json's "profile".
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace mite::scenarios {

enum class Stage {
  setup,            // building the world, the robots and the static scene
  physics,          // each physics step: controls, the world step, actuation energy, IMU samples
  camera,           // rendering an exposure and adding its sensor noise
  visual_odometry,  // VO steps on the frame, with their bookkeeping and charges
  label_pass,       // the coverage bound and the label pass for classifiers
  classifier,       // classifying the frame's cards, with their bookkeeping and charges
};
inline constexpr std::size_t kStageCount = 6;
std::string_view stage_name(Stage stage);

struct StageProfile {
  std::array<std::int64_t, kStageCount> nanoseconds{};
  std::array<std::int64_t, kStageCount> calls{};
  void add(Stage stage, std::chrono::steady_clock::duration elapsed);
};

// Times its own lifetime into `profile` under `stage`; does nothing when `profile` is null.
class StageTimer {
 public:
  StageTimer(StageProfile* profile, Stage stage);
  ~StageTimer();
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  StageProfile* profile_;
  Stage stage_;
  std::chrono::steady_clock::time_point start_;
};

// {"run_wall_s", "stages": [{"stage", "calls", "wall_s", "share_of_run"}...], "other_wall_s"}:
// "other" is the run's time outside the named stages (the scheduler, state and energy samples,
// periodic tasks).
nlohmann::json profile_json(const StageProfile& profile, double run_wall_s);
// The table `mite run --profile` prints after the summary.
std::string profile_text(const nlohmann::json& profile);

}  // namespace mite::scenarios
