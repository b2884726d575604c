#include <gtest/gtest.h>
#include <malloc.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/event_queue.hpp"

using namespace mite::sim;

TEST(Scheduler, OrdersByTimeThenPriorityThenInsertion) {
  Scheduler s;
  std::vector<std::string> order;
  s.schedule_at(20, [&] { order.push_back("t20"); });
  s.schedule_at(10, [&] { order.push_back("t10-p1-a"); }, 1);
  s.schedule_at(10, [&] { order.push_back("t10-p0"); }, 0);
  s.schedule_at(10, [&] { order.push_back("t10-p1-b"); }, 1);
  s.schedule_at(10, [&] { order.push_back("t10-pm1"); }, -1);
  s.run();
  EXPECT_EQ(order, (std::vector<std::string>{"t10-pm1", "t10-p0", "t10-p1-a", "t10-p1-b", "t20"}));
  EXPECT_EQ(s.executed(), 5u);
  EXPECT_EQ(s.now(), 20);
}

TEST(Scheduler, ManySameTimeEventsKeepInsertionOrder) {
  Scheduler s;
  std::vector<int> order;
  for (int i = 0; i < 1000; ++i) s.schedule_at(5, [&order, i] { order.push_back(i); });
  s.run();
  ASSERT_EQ(order.size(), 1000u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
}

TEST(Scheduler, CancelledEventsDoNotRun) {
  Scheduler s;
  int ran = 0;
  auto a = s.schedule_at(10, [&] { ran += 1; });
  s.schedule_at(11, [&] { ran += 10; });
  EXPECT_TRUE(s.cancel(a));
  EXPECT_FALSE(s.cancel(a));  // already cancelled
  EXPECT_EQ(s.pending(), 1u);
  s.run();
  EXPECT_EQ(ran, 10);
  EXPECT_FALSE(s.cancel(a));
}

TEST(Scheduler, CancelAfterRunReturnsFalseEvenIfSlotReused) {
  Scheduler s;
  auto a = s.schedule_at(1, [] {});
  s.run();
  int ran = 0;
  s.schedule_at(2, [&] { ++ran; });  // reuses a's slot
  EXPECT_FALSE(s.cancel(a));
  s.run();
  EXPECT_EQ(ran, 1);
}

TEST(Scheduler, EventsInThePastAreAnError) {
  Scheduler s;
  s.schedule_at(100, [] {});
  s.run();
  EXPECT_THROW(s.schedule_at(99, [] {}), PastEventError);
  EXPECT_NO_THROW(s.schedule_at(100, [] {}));
}

TEST(Scheduler, RunUntilStopsAtTheBoundaryAndAdvancesTheClock) {
  Scheduler s;
  std::vector<Time> seen;
  for (Time t : {5, 10, 15}) s.schedule_at(t, [&, t] { seen.push_back(t); });
  s.run_until(10);  // inclusive
  EXPECT_EQ(seen, (std::vector<Time>{5, 10}));
  EXPECT_EQ(s.now(), 10);
  s.run_until(12);
  EXPECT_EQ(s.now(), 12);
  s.run();
  EXPECT_EQ(seen.back(), 15);
}

TEST(Scheduler, PeriodicProcessHasPhaseAndPeriod) {
  Scheduler s;
  std::vector<Time> times;
  s.every(10, 3, [&] { times.push_back(s.now()); });
  s.run_until(45);
  EXPECT_EQ(times, (std::vector<Time>{3, 13, 23, 33, 43}));
}

TEST(Scheduler, PeriodicProcessCanStopItself) {
  Scheduler s;
  int count = 0;
  ProcessId id;
  id = s.every(1, 0, [&] {
    if (++count == 3) s.stop_process(id);
  });
  s.run_until(100);
  EXPECT_EQ(count, 3);
  EXPECT_EQ(s.pending(), 0u);
}

TEST(Scheduler, EventsScheduledDuringRunAtTheSameTimeRunAfterEarlierOnes) {
  Scheduler s;
  std::vector<int> order;
  s.schedule_at(1, [&] {
    order.push_back(1);
    s.schedule_at(1, [&] { order.push_back(3); });
  });
  s.schedule_at(1, [&] { order.push_back(2); });
  s.run();
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3}));
}

TEST(Scheduler, StopEndsTheRunAfterTheCurrentEvent) {
  Scheduler s;
  int ran = 0;
  s.schedule_at(1, [&] {
    ++ran;
    s.stop();
  });
  s.schedule_at(2, [&] { ++ran; });
  s.run_until(10);
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(s.now(), 1);
}

TEST(Time, SecondsConversionRoundsToNearestNanosecond) {
  EXPECT_EQ(from_seconds(0.1), 100'000'000);
  EXPECT_EQ(from_seconds(1.0000000004), 1'000'000'000);
  EXPECT_EQ(from_seconds(-2.5e-9), -2);  // round half to even
  EXPECT_DOUBLE_EQ(to_seconds(1'500'000'000), 1.5);
  EXPECT_THROW(from_seconds(1e300), std::out_of_range);
  EXPECT_THROW(from_seconds(std::nan("")), std::out_of_range);
}

TEST(Scheduler, IsPendingUntilRunOrCancelled) {
  Scheduler s;
  auto a = s.schedule_at(1, [] {});
  auto b = s.schedule_at(2, [] {});
  EXPECT_TRUE(s.is_pending(a));
  s.cancel(b);
  EXPECT_FALSE(s.is_pending(b));
  s.run();
  EXPECT_FALSE(s.is_pending(a));
  EXPECT_FALSE(s.is_pending(EventId{}));
}

// The runner re-predicts a battery's depletion after every physics step: cancel the far event,
// schedule a new one. A million such steps must not keep a million dead heap entries (the soak
// run of docs/RELIABILITY.md grew by 16 KB per simulated second that way), and the events still
// run in (time, priority, insertion) order around the clean-ups.
TEST(Scheduler, CancelledFarEventsDoNotAccumulate) {
  Scheduler s;
  bool in_order = true, extra_pending = false;
  int step = 0, extras = 0;
  const auto far_event = [&] { in_order = false; };  // always cancelled before its time
  EventId far = s.schedule_at(1'000'000'000'000, far_event);
  const auto in_use = [] {
    const auto m = mallinfo2();
    return m.uordblks + m.hblkhd;  // small blocks and mmapped ones (a big vector)
  };
  std::size_t before = 0;
  s.every(1000, 0, [&] {
    if (step == 1000) before = in_use();  // after the vectors reached their working size
    if (extra_pending) in_order = false;  // the previous step's extra event must have run
    ++step;
    s.cancel(far);
    far = s.schedule_at(1'000'000'000'000 - step, far_event);
    if (step % 7 == 0) {  // same time, lower priority: runs right after this step
      extra_pending = true;
      s.schedule_in(0, [&] {
        if (!extra_pending) in_order = false;
        extra_pending = false;
        ++extras;
      }, 1);
    }
  });
  s.run_until(1'000'000'000);  // 1e6 + 1 steps
  const std::size_t after = in_use();
  EXPECT_EQ(step, 1'000'001);
  EXPECT_EQ(extras, step / 7);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(s.pending(), 2u);  // the far event and the next step
  if (before == 0) GTEST_SKIP() << "mallinfo2 does not see this allocator (a sanitizer build)";
  EXPECT_LT(after, before + (1u << 20)) << "the heap kept the cancelled entries: " << (after - before) << " bytes more";
}
