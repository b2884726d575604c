// The workload task: generic periodic work that exercises the placement machinery. Its keys
// say what one invocation costs: MACs of one precision, element-wise ops, and the bits that go
// up and come back when it is offloaded; that is its counting rule.
#include "scenarios/tasks/task.hpp"

namespace mite::scenarios {
namespace {

void read_workload(ObjectReader& task, TaskReadContext&, TaskConfig& config) {
  energy::TaskWork& work = config.work;
  const std::int64_t macs = task.integer("macs", 0, 0, std::int64_t{1} << 50);
  const std::string precision = task.choice("precision", "fp32", {"fp32", "int8", "ternary"});
  if (precision == "fp32") work.compute.macs_fp32 = macs;
  else if (precision == "int8") work.compute.macs_int8 = macs;
  else work.compute.macs_ternary = macs;
  work.compute.elementwise_ops = task.integer("elementwise_ops", 0, 0, std::int64_t{1} << 50);
  work.input_bits = task.integer("input_bits", 0, 0, std::int64_t{1} << 40);
  work.output_bits = task.integer("output_bits", 0, 0, std::int64_t{1} << 40);
}

class WorkloadTask : public Task {
 public:
  explicit WorkloadTask(const TaskConfig& config) : work_(config.work) {}

  // Trace: "invoke" (1 if offloaded), then "result" or "lost" (offloaded, latency, start time).
  void run(TaskContext& context) override {
    const double started_s = sim::to_seconds(context.now());
    TaskContext* on = &context;
    const auto placement = context.invoke(work_, [on, started_s](energy::Placement where, sim::Time latency, bool delivered) {
      on->record(delivered ? "result" : "lost", {where == energy::Placement::offload ? 1.0 : 0.0, sim::to_seconds(latency), started_s});
    });
    context.record("invoke", {placement == energy::Placement::offload ? 1.0 : 0.0});
  }

 private:
  energy::TaskWork work_;
};

}  // namespace

TaskKind task_kind_workload() {
  // No report section (its tally in robots[].tasks is all it reports), no stage (its time counts as "other").
  return {.name = "workload", .trigger = TaskTrigger::period, .report_section = "", .needs_labels = false,
          .stage = std::nullopt, .read = read_workload, .make = make_task<WorkloadTask>, .link = {}, .ends_run = false};
}

}  // namespace mite::scenarios
