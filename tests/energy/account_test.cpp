#include "energy/account.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "energy/draw.hpp"

namespace mite::energy {
namespace {

// remaining() if the account were advanced to `t`, without touching `account`.
Femtojoules remaining_at(EnergyAccount account, sim::Time t) {
  account.advance(t);
  return account.remaining();
}

TEST(Account, RefusesBadCapacitiesByName) {
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), 0.9e-15, 9000.001, 1e5}) {
    const auto problems = validate(BatteryParams{bad});
    ASSERT_EQ(problems.size(), 1u) << bad;
    EXPECT_EQ(problems[0].rfind("capacity_j: expected a number in [1e-15, 9000] J, got ", 0), 0u) << problems[0];
    EXPECT_THROW(EnergyAccount(CostModel{}, BatteryParams{bad}), std::invalid_argument);
  }
  EXPECT_TRUE(validate(BatteryParams{9000.0}).empty());
  EXPECT_EQ(EnergyAccount(CostModel{}, BatteryParams{9000.0}).capacity(), 9000 * kFemtojoulesPerJoule);
  EXPECT_EQ(EnergyAccount(CostModel{}, BatteryParams{1e-15}).capacity(), 1);
}

TEST(Account, DepletionTimeIsExactForAConstantDraw) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});  // 1 J
  account.set_draw(0, Category::idle, "base", 1e-3);
  // Analytic: 1 J / 1 mW = 1000 s.
  ASSERT_EQ(account.depletion_time(), 1000 * sim::kSecond);
  EXPECT_EQ(remaining_at(account, 1000 * sim::kSecond), 0);
  EXPECT_GT(remaining_at(account, 1000 * sim::kSecond - 1), 0);
}

TEST(Account, AFarAdvanceDepletesInsteadOfOverflowing) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  account.set_draw(0, Category::actuation, "rotors", 1'000.0);  // 1 J lasts 1 ms
  account.advance(100'000 * sim::kSecond);  // 1e8 J would not fit in femtojoules
  EXPECT_EQ(account.depleted_at(), sim::kMillisecond);
  EXPECT_EQ(account.ledger().total(), kFemtojoulesPerJoule);
}

TEST(Account, DepletionTimeIsExactWhenTheAnswerIsNotAWholeNanosecond) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  account.set_draw(0, Category::actuation, "leg0", 3.0);
  // Analytic: 1e15 fJ / 3e6 fJ per ns = 333'333'333.33 ns, rounded up.
  const auto t = account.depletion_time();
  ASSERT_EQ(t, 333'333'334);
  EXPECT_EQ(remaining_at(account, *t), 0);
  EXPECT_GT(remaining_at(account, *t - 1), 0);
}

TEST(Account, TheDrawThatCrossesZeroGetsOnlyWhatWasLeft) {
  // 3 W for 333,333,334 ns would be 1,000,000,002,000,000 fJ: the last nanosecond is cut to
  // what the 1 J battery still held, shared between the draws in booking order.
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  account.set_draw(0, Category::actuation, "leg0", 2.0);
  account.set_draw(0, Category::idle, "base", 1.0);
  account.advance(sim::kSecond);
  EXPECT_EQ(account.depleted_at(), 333'333'334);
  EXPECT_EQ(account.remaining(), 0);
  EXPECT_EQ(account.ledger().total(), account.capacity());
  const LedgerEntry* leg = account.ledger().find(Category::actuation, "leg0", Unit::nanosecond);
  const LedgerEntry* idle = account.ledger().find(Category::idle, "base", Unit::nanosecond);
  ASSERT_NE(leg, nullptr);
  ASSERT_NE(idle, nullptr);
  EXPECT_EQ(leg->count, 333'333'334);
  EXPECT_EQ(leg->energy, 666'666'668'000'000);                // 2 W x 333,333,334 ns: all of it
  EXPECT_EQ(idle->energy, 1'000'000'000'000'000 - leg->energy);  // 1 W: only what was left
}

TEST(Account, AOneOffChargeThatCrossesZeroGetsOnlyWhatWasLeft) {
  EnergyAccount account(CostModel{}, BatteryParams{1e-3});  // 1 mJ
  account.charge(0, radio_rx_usage(500'000));  // 0.5 mJ at 1 nJ per bit
  // 0.6 mJ of compute in two usages: the first (0.4 mJ) is paid in full, the second gets the
  // 0.1 mJ left of its 0.2 mJ, and half its count.
  const Femtojoules booked = account.charge(
      7, std::vector<Usage>{compute_usage("vo", Precision::fp32, 400'000'000), elementwise_usage("vo", 200'000'000)});
  EXPECT_EQ(booked, 500'000'000'000);
  EXPECT_EQ(account.depleted_at(), 7);
  EXPECT_EQ(account.remaining(), 0);
  EXPECT_EQ(account.ledger().total(), account.capacity());
  const LedgerEntry* ops = account.ledger().find(Category::compute, "vo", Unit::elementwise_op);
  ASSERT_NE(ops, nullptr);
  EXPECT_EQ(ops->energy, 100'000'000'000);
  EXPECT_EQ(ops->count, 100'000'000);
  // Nothing after the depletion instant: charges and draws book nothing.
  EXPECT_EQ(account.charge(8, radio_tx_usage(1'000)), 0);
  account.set_draw(9, Category::idle, "base", 1.0);
  account.advance(sim::kSecond);
  EXPECT_EQ(account.draw_watts(Category::idle, "base"), 0.0);
  EXPECT_EQ(account.ledger().total(), account.capacity());
  EXPECT_EQ(account.ledger().find(Category::radio, "tx", Unit::bit_sent), nullptr);
}

TEST(Account, DepletionTimeAccountsForEarlierChargesAndSeveralDraws) {
  EnergyAccount account(CostModel{}, BatteryParams{1e-3});  // 1 mJ
  account.charge(0, pixel_read_usage("camera", 128 * 128));  // 10 uJ
  account.set_draw(sim::kSecond, Category::idle, "base", 10e-6);
  account.set_draw(2 * sim::kSecond, Category::actuation, "leg0", 90e-6);
  // At 2 s: 1 mJ - 10 uJ - 10 uJ = 980 uJ left, drawn at 100 uW: 9.8 s more.
  EXPECT_EQ(account.remaining(), 980'000'000'000);
  const auto t = account.depletion_time();
  ASSERT_EQ(t, 2 * sim::kSecond + 9'800'000'000);
  EXPECT_EQ(remaining_at(account, *t), 0);
  EXPECT_GT(remaining_at(account, *t - 1), 0);
}

TEST(Account, CallbacksFireOnceAtTheCrossingEvenIfTheRunnerAdvancesPastIt) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  std::vector<sim::Time> fired;
  account.on_depleted([&](sim::Time t) { fired.push_back(t); });
  account.on_depleted([&](sim::Time t) { fired.push_back(t + 1); });
  account.set_draw(0, Category::idle, "base", 1.0);  // empty after 1 s
  account.advance(5 * sim::kSecond);
  ASSERT_EQ(fired.size(), 2u);
  EXPECT_EQ(fired[0], sim::kSecond);
  EXPECT_EQ(fired[1], sim::kSecond + 1);  // registration order
  EXPECT_EQ(account.depleted_at(), sim::kSecond);
  // An empty battery supplies nothing: the draw stopped at the crossing.
  EXPECT_EQ(account.draw_watts(Category::idle, "base"), 0.0);
  EXPECT_EQ(account.remaining(), 0);
  EXPECT_EQ(account.ledger().total(), kFemtojoulesPerJoule);
  const LedgerEntry* idle = account.ledger().find(Category::idle, "base", Unit::nanosecond);
  ASSERT_NE(idle, nullptr);
  EXPECT_EQ(idle->count, sim::kSecond);
  // Later charges book nothing (an empty battery supplies nothing) and never fire again.
  EXPECT_EQ(account.charge(6 * sim::kSecond, radio_tx_usage(10)), 0);
  account.advance(7 * sim::kSecond);
  EXPECT_EQ(fired.size(), 2u);
  EXPECT_EQ(account.remaining(), 0);
  EXPECT_EQ(account.ledger().total(), kFemtojoulesPerJoule);
  EXPECT_EQ(account.depletion_time(), std::nullopt);
  EXPECT_EQ(account.battery_fraction(), 0.0);
}

TEST(Account, ADiscreteChargeThatEmptiesTheBatteryDepletesAtItsTime) {
  EnergyAccount account(CostModel{}, BatteryParams{1e-3});  // 1 mJ
  int fired = 0;
  sim::Time when = -1;
  account.on_depleted([&](sim::Time t) {
    ++fired;
    when = t;
  });
  account.set_draw(0, Category::idle, "base", 1e-6);
  // 0.5 s of idle is 0.5 uJ; then offloading one frame costs 1.31072 mJ, more than is left:
  // the uplink gets what was left, and the share of its bits that energy paid for.
  const Femtojoules fj = account.charge(sim::kSecond / 2, radio_tx_usage(128 * 128 * 8));
  EXPECT_EQ(fj, 1'000'000'000'000 - 500'000'000);
  EXPECT_EQ(fired, 1);
  EXPECT_EQ(when, sim::kSecond / 2);
  EXPECT_TRUE(account.depleted());
  EXPECT_EQ(account.remaining(), 0);
  EXPECT_EQ(account.ledger().total(), account.capacity());
  EXPECT_EQ(account.ledger().find(Category::radio, "tx", Unit::bit_sent)->count, 128 * 128 * 8 * fj / 1'310'720'000'000);
  EXPECT_EQ(account.draw_watts(Category::idle, "base"), 0.0);
  EXPECT_EQ(account.depletion_time(), std::nullopt);
}

TEST(Account, ExactlyEmptyIsDepleted) {
  EnergyAccount account(CostModel{}, BatteryParams{10e-6});  // exactly one frame read
  bool fired = false;
  account.on_depleted([&](sim::Time) { fired = true; });
  account.charge(3, pixel_read_usage("camera", 128 * 128));
  EXPECT_TRUE(fired);
  EXPECT_EQ(account.remaining(), 0);
  EXPECT_EQ(account.depleted_at(), 3);
}

TEST(Account, LedgerTotalEqualsEnergyTakenFromTheBattery) {
  EnergyAccount account(CostModel{}, BatteryParams{2.0});
  sim::Time t = 0;
  for (int i = 0; i < 1'000; ++i) {
    t += 1'234'567;
    account.set_draw(t, Category::actuation, "leg" + std::to_string(i % 3), 1e-4 * (i % 7));
    account.charge(t, compute_usage("classifier", Precision::int8, 10'000 + i));
    account.set_draw(t, Category::idle, "base", 3.3e-7);
  }
  account.advance(t + sim::kSecond);
  ASSERT_FALSE(account.depleted());
  EXPECT_EQ(account.capacity() - account.remaining(), account.ledger().total());
  Femtojoules sum = 0;
  for (const LedgerEntry& e : account.ledger().entries()) sum += e.energy;
  EXPECT_EQ(sum, account.ledger().total());
}

TEST(Account, BookingInPiecesMatchesThePrediction) {
  // Advancing in many small steps books rounded pieces; the prediction made at the last change
  // must still be exact because it starts from what was booked.
  EnergyAccount account(CostModel{}, BatteryParams{1e-6});  // 1 uJ
  account.set_draw(0, Category::idle, "base", 0.7e-6);
  for (sim::Time t = 7; t < 1'000'000; t += 7919) account.advance(t);
  const auto t = account.depletion_time();
  ASSERT_TRUE(t.has_value());
  EXPECT_LE(remaining_at(account, *t), 0);
  EXPECT_GT(remaining_at(account, *t - 1), 0);
}

TEST(Account, UnlimitedSupplyBooksButNeverDepletes) {
  EnergyAccount account{CostModel{}};
  account.set_draw(0, Category::idle, "base", 1.0);
  EXPECT_EQ(account.depletion_time(), std::nullopt);
  account.advance(100 * sim::kSecond);
  EXPECT_FALSE(account.depleted());
  EXPECT_EQ(account.ledger().total(), 100 * kFemtojoulesPerJoule);
  EXPECT_EQ(account.battery_fraction(), 1.0);
}

TEST(Account, NoDrawMeansNoDepletionTime) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  EXPECT_EQ(account.depletion_time(), std::nullopt);
  account.set_draw(0, Category::idle, "base", 1.0);
  account.set_draw(10, Category::idle, "base", 0.0);  // removed
  EXPECT_EQ(account.depletion_time(), std::nullopt);
  EXPECT_EQ(account.ledger().total(), 10'000'000);
}

TEST(Account, RefusesTimeGoingBackwardsAndBadDraws) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  account.advance(100);
  EXPECT_THROW(account.advance(99), std::invalid_argument);
  EXPECT_THROW(account.set_draw(100, Category::idle, "base", -1.0), std::invalid_argument);
  EXPECT_THROW(account.charge(100, compute_usage("c", Precision::fp32, -5)),
               std::invalid_argument);
  EXPECT_EQ(account.ledger().total(), 0);
}

TEST(Account, ABadUsageInABatchBooksNothing) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  const std::vector<Usage> usages = {compute_usage("c", Precision::fp32, 5),
                                     compute_usage("c", Precision::int8, -1)};
  EXPECT_THROW(account.charge(0, usages), std::invalid_argument);
  EXPECT_EQ(account.ledger().total(), 0);
  EXPECT_EQ(account.remaining(), account.capacity());
}

TEST(Account, SamplesAreCumulativePerCategory) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  account.set_draw(0, Category::idle, "base", 1e-6);
  account.charge(0, compute_usage("classifier", Precision::fp32, 1'000));
  const EnergySample first = account.sample(sim::kSecond);
  account.charge(sim::kSecond, radio_rx_usage(8));
  const EnergySample second = account.sample(2 * sim::kSecond);
  EXPECT_EQ(first.by_category[static_cast<std::size_t>(Category::compute)], 1'000'000);
  EXPECT_EQ(first.by_category[static_cast<std::size_t>(Category::idle)], 1'000'000'000);
  EXPECT_EQ(first.total, 1'001'000'000);
  EXPECT_EQ(second.by_category[static_cast<std::size_t>(Category::radio)], 8'000'000);
  EXPECT_EQ(second.by_category[static_cast<std::size_t>(Category::idle)], 2'000'000'000);
  EXPECT_EQ(second.total, 2'009'000'000);
  EXPECT_EQ(second.battery_remaining, kFemtojoulesPerJoule - 2'009'000'000);
}

}  // namespace
}  // namespace mite::energy
