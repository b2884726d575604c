#include <stdexcept>

#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {

// MITE_TASK_KINDS (scenarios/CMakeLists.txt) lists the kinds; tasks/KIND.cpp defines task_kind_KIND().
#define MITE_TASK_KIND(kind) TaskKind task_kind_##kind();
#include "scenarios/task_kinds.inc"
#undef MITE_TASK_KIND

const std::vector<TaskKind>& task_kinds() {
#define MITE_TASK_KIND(kind) task_kind_##kind(),
  static const std::vector<TaskKind> kinds = {
#include "scenarios/task_kinds.inc"
  };
#undef MITE_TASK_KIND
  return kinds;
}

const TaskKind& task_kind(std::string_view name) {
  for (const TaskKind& kind : task_kinds())
    if (kind.name == name) return kind;
  throw std::logic_error("no task kind \"" + std::string(name) + "\"");
}

}  // namespace mite::scenarios
