// The energy/ API driven the way the runner will drive it: a periodic offloadable task on a
// battery-powered robot, with the depletion event scheduled from depletion_time().
#include <gtest/gtest.h>

#include <functional>
#include <queue>
#include <tuple>
#include <vector>

#include "energy/account.hpp"
#include "energy/placement.hpp"
#include "energy/task_tally.hpp"

namespace mite::energy {
namespace {

struct Outcome {
  std::optional<sim::Time> depleted_at;
  std::optional<sim::Time> last_predicted_depletion;
  TaskTally tally;
  Femtojoules ledger_total = 0;
  Femtojoules battery_used = 0;
  Femtojoules radio = 0;
  Femtojoules compute = 0;
};

// A minimal event loop: (time, insertion sequence) order, like sim/'s queue.
class Loop {
 public:
  void at(sim::Time t, std::function<void()> action) { events_.push({t, seq_++, std::move(action)}); }
  void run_until(sim::Time end, const bool& stopped) {
    while (!events_.empty() && !stopped) {
      Event e = events_.top();
      if (e.time > end) break;
      events_.pop();
      now_ = e.time;
      e.action();
    }
  }
  sim::Time now() const { return now_; }

 private:
  struct Event {
    sim::Time time;
    std::uint64_t seq;
    std::function<void()> action;
    bool operator>(const Event& o) const { return std::tie(time, seq) > std::tie(o.time, o.seq); }
  };
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events_;
  std::uint64_t seq_ = 0;
  sim::Time now_ = 0;
};

Outcome run(PlacementPolicy policy) {
  CostModel prices;
  prices.idle_power_w = 1e-3;  // 1 mW: a 10 mJ battery lasts 10 s idling
  EnergyAccount account(prices, BatteryParams{10e-3});
  const sim::ProcessorParams processor{1e8, 1e8};
  const sim::LinkParams link;
  BaseStation base;
  base.processor = {1e12, 1e12};
  const sim::Time period = sim::kSecond / 2;
  TaskWork work;
  work.compute.macs_fp32 = 782'368;
  work.input_bits = 128 * 128 * 8;
  work.output_bits = 4;

  Loop loop;
  Outcome out;
  bool stopped = false;
  std::uint64_t depletion_generation = 0;
  account.on_depleted([&](sim::Time t) {
    stopped = true;
    out.depleted_at = t;
  });
  // After every change the runner re-asks and (re)schedules; stale events are ignored.
  auto reschedule_depletion = [&] {
    const std::uint64_t generation = ++depletion_generation;
    if (auto t = account.depletion_time()) {
      out.last_predicted_depletion = *t;
      loop.at(*t, [&, generation] {
        if (generation == depletion_generation) account.advance(loop.now());
      });
    }
  };
  account.set_draw(0, Category::idle, "base", prices.idle_power_w);
  reschedule_depletion();

  std::function<void()> invoke = [&] {
    const sim::Time now = loop.now();
    account.charge(now, pixel_read_usage("camera", 128 * 128));
    const PlacementEstimates est = estimate_placements("classifier", work, account, processor, link, base);
    const Placement where = choose_placement(policy, AdaptiveRule{}, {account.battery_fraction(), true}, est);
    record_invocation(out.tally, where, est);
    if (where == Placement::onboard) {
      account.charge(now, est.onboard.usages);
    } else {
      account.charge(now, est.offload.uplink);
      loop.at(now + est.offload.latency, [&, est] {
        account.charge(loop.now(), est.offload.downlink);
        reschedule_depletion();
      });
    }
    reschedule_depletion();
    loop.at(now + period, invoke);
  };
  loop.at(0, invoke);
  loop.run_until(60 * sim::kSecond, stopped);
  account.advance(loop.now());

  out.ledger_total = account.ledger().total();
  out.battery_used = account.capacity() - account.remaining();
  out.radio = account.ledger().category_total(Category::radio);
  out.compute = account.ledger().category_total(Category::compute);
  return out;
}

TEST(RunnerFlow, OffloadingEmptiesTheBatteryFirst) {
  const Outcome onboard = run(PlacementPolicy::onboard);
  const Outcome offload = run(PlacementPolicy::offload);
  ASSERT_TRUE(onboard.depleted_at.has_value());
  ASSERT_TRUE(offload.depleted_at.has_value());
  EXPECT_LT(*offload.depleted_at, *onboard.depleted_at);

  // On board the idle draw empties the battery, at the nanosecond that was predicted.
  EXPECT_EQ(onboard.depleted_at, onboard.last_predicted_depletion);
  EXPECT_EQ(onboard.radio, 0);
  EXPECT_EQ(onboard.tally.offloaded, 0);
  EXPECT_EQ(onboard.compute, onboard.tally.invocations * 782'368'000);
  // 10 mJ at ~1 mW + 10.78 uJ per 0.5 s: about 9.8 s, 20 invocations.
  EXPECT_GT(*onboard.depleted_at, 9 * sim::kSecond);
  EXPECT_LT(*onboard.depleted_at, 10 * sim::kSecond);

  // Offloaded: every invocation costs the robot 1.31072 mJ of uplink.
  EXPECT_EQ(offload.compute, 0);
  EXPECT_EQ(offload.tally.offloaded, offload.tally.invocations);
  EXPECT_EQ(offload.tally.offload, offload.tally.invocations * (1'310'720'000'000 + 4'000'000));
  EXPECT_LT(*offload.depleted_at, 5 * sim::kSecond);

  for (const Outcome* o : {&onboard, &offload}) {
    EXPECT_EQ(o->ledger_total, o->battery_used);
    EXPECT_EQ(o->battery_used, 10'000'000'000'000);  // all of it, and not a femtojoule more
  }
}

TEST(RunnerFlow, AdaptiveOffloadsUntilTheThresholdThenRunsOnBoard) {
  const Outcome adaptive = run(PlacementPolicy::adaptive);
  EXPECT_GT(adaptive.tally.offloaded, 0);
  EXPECT_LT(adaptive.tally.offloaded, adaptive.tally.invocations);
  EXPECT_GT(adaptive.compute, 0);
  EXPECT_EQ(adaptive.ledger_total, adaptive.battery_used);
}

TEST(RunnerFlow, IsDeterministic) {
  const Outcome a = run(PlacementPolicy::adaptive);
  const Outcome b = run(PlacementPolicy::adaptive);
  EXPECT_EQ(a.depleted_at, b.depleted_at);
  EXPECT_EQ(a.ledger_total, b.ledger_total);
  EXPECT_EQ(a.tally.offloaded, b.tally.offloaded);
}

}  // namespace
}  // namespace mite::energy
