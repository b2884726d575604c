#include "scenarios/tasks/numeric_guards.hpp"

#include <cmath>
#include <cstdio>

#include "scenarios/run/runner.hpp"

namespace mite::scenarios {
namespace {

std::string where(const char* what, const std::string& robot, const std::string& task, sim::Time at) {
  return std::string(what) + ": robot '" + robot + "', task '" + task + "' at t = " + sim::format_time(at) + ": ";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void check_vo_pose(const navigate::Pose& pose, const std::string& robot, const std::string& task, sim::Time at) {
  const auto& m = pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(m(r, c))) {
        const auto t = pose.translation();
        throw SimulationFailure(where("visual odometry diverged", robot, task, at) + "the pose is not finite (entry (" +
                                std::to_string(r) + ", " + std::to_string(c) + ") is " + number(m(r, c)) + "; translation " +
                                number(t.x()) + " " + number(t.y()) + " " + number(t.z()) + "); no report written");
      }
}

void check_classifier_output(const classify::FrameClassification& answer, const std::string& robot, const std::string& task,
                             sim::Time at) {
  const auto check = [&](const std::vector<float>& values, const char* name) {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]))
        throw SimulationFailure(where("network output is not finite", robot, task, at) + name + " " + std::to_string(i) + " of " +
                                std::to_string(values.size()) + " is " + number(values[i]) + "; no report written");
  };
  check(answer.logits, "logit");
  check(answer.probabilities, "probability");
}

}  // namespace mite::scenarios
