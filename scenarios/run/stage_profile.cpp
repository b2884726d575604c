#include "scenarios/run/stage_profile.hpp"

#include <cstdio>

namespace mite::scenarios {

std::string_view stage_name(Stage stage) {
  switch (stage) {
    case Stage::setup: return "setup";
    case Stage::physics: return "physics";
    case Stage::camera: return "camera";
    case Stage::visual_odometry: return "visual_odometry";
    case Stage::label_pass: return "label_pass";
    case Stage::classifier: return "classifier";
  }
  return "?";
}

void StageProfile::add(Stage stage, std::chrono::steady_clock::duration elapsed) {
  const auto i = static_cast<std::size_t>(stage);
  nanoseconds[i] += std::chrono::duration_cast<std::chrono::nanoseconds>(elapsed).count();
  ++calls[i];
}

StageTimer::StageTimer(StageProfile* profile, Stage stage) : profile_(profile), stage_(stage) {
  if (profile_ != nullptr) start_ = std::chrono::steady_clock::now();
}

StageTimer::~StageTimer() {
  if (profile_ != nullptr) profile_->add(stage_, std::chrono::steady_clock::now() - start_);
}

nlohmann::json profile_json(const StageProfile& profile, double run_wall_s) {
  nlohmann::json stages = nlohmann::json::array();
  double named_s = 0.0;
  for (std::size_t i = 0; i < kStageCount; ++i) {
    const double wall_s = static_cast<double>(profile.nanoseconds[i]) * 1e-9;
    named_s += wall_s;
    stages.push_back({{"stage", stage_name(static_cast<Stage>(i))},
                      {"calls", profile.calls[i]},
                      {"wall_s", wall_s},
                      {"share_of_run", run_wall_s > 0.0 ? wall_s / run_wall_s : 0.0}});
  }
  return {{"run_wall_s", run_wall_s}, {"stages", stages}, {"other_wall_s", run_wall_s > named_s ? run_wall_s - named_s : 0.0}};
}

std::string profile_text(const nlohmann::json& profile) {
  std::string text = "where the run's wall time went (--profile):\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-16s %8s %10s %7s %11s\n", "stage", "calls", "wall", "share", "per call");
  text += line;
  const double run_s = profile["run_wall_s"].get<double>();
  for (const auto& s : profile["stages"]) {
    const auto calls = s["calls"].get<std::int64_t>();
    const double wall_s = s["wall_s"].get<double>();
    std::snprintf(line, sizeof line, "  %-16s %8lld %8.4f s %5.1f %% %8.3f ms\n", s["stage"].get<std::string>().c_str(),
                  static_cast<long long>(calls), wall_s, 100.0 * s["share_of_run"].get<double>(),
                  calls > 0 ? 1e3 * wall_s / static_cast<double>(calls) : 0.0);
    text += line;
  }
  const double other_s = profile["other_wall_s"].get<double>();
  std::snprintf(line, sizeof line, "  %-16s %8s %8.4f s %5.1f %%\n", "other", "", other_s, run_s > 0.0 ? 100.0 * other_s / run_s : 0.0);
  text += line;
  std::snprintf(line, sizeof line, "  %-16s %8s %8.4f s\n", "the run", "", run_s);
  text += line;
  return text;
}

}  // namespace mite::scenarios
