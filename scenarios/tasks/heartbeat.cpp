// The heartbeat task, a toy kind (docs/TASKS.md "Adding a task kind"): every period_s a status
// message of `bits` bits. Offloaded, it goes up the radio; on board it costs nothing. Counting
// rule: no compute, the message's bits up, nothing back.
#include <any>

#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {
namespace {

struct HeartbeatSettings {
  std::int64_t bits = 64;
};

class HeartbeatTask : public Task {
 public:
  explicit HeartbeatTask(const TaskConfig& config) {
    work_.input_bits = std::any_cast<const HeartbeatSettings&>(config.settings).bits;
  }

  // Trace: "beat" (its number, latency) when it arrives, "lost" when the radio lost it.
  void run(TaskContext& context) override {
    const double beat = static_cast<double>(++beats_);
    TaskContext* on = &context;
    context.invoke(work_, [on, beat](energy::Placement, sim::Time latency, bool delivered) {
      on->record(delivered ? "beat" : "lost", {beat, sim::to_seconds(latency)});
    });
  }

 private:
  energy::TaskWork work_;
  std::int64_t beats_ = 0;
};

}  // namespace

TaskKind task_kind_heartbeat() {
  TaskKind kind;
  kind.name = "heartbeat";
  kind.read = [](ObjectReader& task, TaskReadContext&, TaskConfig& config) {
    config.settings = HeartbeatSettings{task.integer("bits", 64, 1, std::int64_t{1} << 40)};
  };
  kind.make = [](const TaskConfig& config) { return std::make_unique<HeartbeatTask>(config); };
  return kind;
}

}  // namespace mite::scenarios
