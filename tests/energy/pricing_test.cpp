// The paper's arithmetic (shared/specs/energy.md) must come out exactly.
#include <gtest/gtest.h>

#include "energy/usage.hpp"

namespace mite::energy {
namespace {

TEST(PaperArithmetic, OffloadingOneFrameCosts1_31072Millijoules) {
  const CostModel model;  // 1 nJ/bit, x10 networking overhead
  const std::int64_t frame_bits = 128 * 128 * 8;
  ASSERT_EQ(frame_bits, 131'072);
  EXPECT_EQ(bits_on_air(frame_bits, model.networking_overhead), 1'310'720);
  const Femtojoules fj = price(radio_tx_usage(frame_bits), model);
  EXPECT_EQ(fj, 1'310'720'000'000);  // 1.31072 mJ in fJ
  EXPECT_EQ(joules_from_femtojoules(fj), 1.31072e-3);
}

TEST(PaperArithmetic, MicroBotNetInferenceCosts0_782368Microjoules) {
  const CostModel model;  // 1 pJ per fp32 MAC
  const Femtojoules fj = price(compute_usage("classifier", Precision::fp32, 782'368), model);
  EXPECT_EQ(fj, 782'368'000);
  EXPECT_EQ(joules_from_femtojoules(fj), 0.782368e-6);
}

TEST(PaperArithmetic, ReadingA128x128FrameCosts10Microjoules) {
  const CostModel model;
  const Femtojoules fj = price(pixel_read_usage("camera", 128 * 128), model);
  EXPECT_EQ(fj, 10'000'000'000);
  EXPECT_EQ(joules_from_femtojoules(fj), 10e-6);
}

TEST(Pricing, EachUnitUsesItsOwnPrice) {
  CostModel model;
  model.mac_fp32_pj = 2.0;
  model.mac_int8_pj = 0.25;
  model.mac_ternary_pj = 0.125;
  model.elementwise_op_pj = 0.5;
  model.comparison_pj = 0.75;
  model.pixel_read_nj = 3.0;
  model.radio_tx_nj_per_bit = 2.0;
  model.radio_rx_nj_per_bit = 0.5;
  model.networking_overhead = 3.0;
  model.actuator_efficiency = 0.5;
  EXPECT_EQ(price(compute_usage("c", Precision::fp32, 1000), model), 2'000'000);
  EXPECT_EQ(price(compute_usage("c", Precision::int8, 1000), model), 250'000);
  EXPECT_EQ(price(compute_usage("c", Precision::ternary, 1000), model), 125'000);
  EXPECT_EQ(price(elementwise_usage("c", 1000), model), 500'000);
  EXPECT_EQ(price(comparison_usage("c", 1000), model), 750'000);
  EXPECT_EQ(price(pixel_read_usage("camera", 10), model), 30'000'000);
  EXPECT_EQ(price(radio_tx_usage(10), model), 60'000'000);  // 30 bits on air x 2 nJ
  EXPECT_EQ(price(radio_rx_usage(10), model), 5'000'000);   // no overhead on receiving
  EXPECT_EQ(price(mechanical_work_usage("leg2", 1e-9), model), 2'000'000);  // 1 nJ / 0.5
}

TEST(Pricing, Int8MacIsHorowitzMultPlusAdd) {
  const CostModel model;
  // 0.2 pJ + 0.03 pJ = 230 fJ per MAC, to the nearest femtojoule over a million MACs.
  EXPECT_EQ(price(compute_usage("c", Precision::int8, 1'000'000), model), 230'000'000);
  EXPECT_EQ(price(compute_usage("c", Precision::ternary, 1'000'000), model), 30'000'000);
}

TEST(Pricing, RoundsOnceToTheNearestFemtojoule) {
  CostModel model;
  model.mac_fp32_pj = 0.0004;  // 0.4 fJ per MAC
  EXPECT_EQ(price(compute_usage("c", Precision::fp32, 1), model), 0);
  EXPECT_EQ(price(compute_usage("c", Precision::fp32, 2), model), 1);   // 0.8 fJ
  EXPECT_EQ(price(compute_usage("c", Precision::fp32, 10), model), 4);  // 4 fJ, not 10 x 0
  model.mac_fp32_pj = 0.0005;  // 0.5 fJ: halves go away from zero
  EXPECT_EQ(price(compute_usage("c", Precision::fp32, 1), model), 1);
}

TEST(Pricing, FractionalOverheadRoundsToWholeBitsOnAir) {
  EXPECT_EQ(bits_on_air(100, 1.1), 110);
  EXPECT_EQ(bits_on_air(3, 1.5), 5);  // 4.5 rounds away from zero
  EXPECT_EQ(bits_on_air(0, 10.0), 0);
  EXPECT_THROW(bits_on_air(-1, 10.0), std::invalid_argument);
}

TEST(Pricing, RefusesNegativeCountsAndDurations) {
  const CostModel model;
  EXPECT_THROW(price(compute_usage("c", Precision::fp32, -1), model), std::invalid_argument);
  EXPECT_THROW(price(Usage{Category::idle, "base", Unit::nanosecond, 5}, model), std::invalid_argument);
  EXPECT_THROW(mechanical_work_usage("leg", -1e-9), std::invalid_argument);
}

TEST(Pricing, RefusesEnergiesBeyondTheFemtojouleRange) {
  CostModel model;
  model.mac_fp32_pj = 1e9;  // 1 mJ per MAC
  EXPECT_THROW(price(compute_usage("c", Precision::fp32, 10'000'000), model), std::overflow_error);
}

TEST(Pricing, OpCountsSplitByPrecisionInAFixedOrder) {
  sim::OpCounts work;
  work.macs_fp32 = 5;
  work.macs_ternary = 7;
  work.elementwise_ops = 3;
  work.comparisons = 2;
  EXPECT_EQ(work.total_macs(), 12);
  const auto usages = compute_usages("classifier", work);
  ASSERT_EQ(usages.size(), 4u);
  EXPECT_EQ(usages[0].unit, Unit::mac_fp32);
  EXPECT_EQ(usages[1].unit, Unit::mac_ternary);
  EXPECT_EQ(usages[2].unit, Unit::elementwise_op);
  EXPECT_EQ(usages[3].unit, Unit::comparison);
  for (const Usage& u : usages) {
    EXPECT_EQ(u.category, Category::compute);
    EXPECT_EQ(u.component, "classifier");
  }
  const CostModel model;
  EXPECT_EQ(price_all(usages, model), 5'000 + 7 * 30 + 3'000 + 2'000);
}

TEST(Names, CategoriesRoundTrip) {
  for (Category c : kAllCategories) EXPECT_EQ(category_from_name(category_name(c)), c);
  EXPECT_EQ(category_from_name("thinking"), std::nullopt);
  EXPECT_EQ(unit_name(Unit::bit_sent), "bit_sent");
  EXPECT_EQ(unit_name(Unit::mechanical_femtojoule), "mechanical_fJ");
}

}  // namespace
}  // namespace mite::energy
