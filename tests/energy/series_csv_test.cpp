#include "energy/series_csv.hpp"
#include "sim/problems.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

namespace mite::energy {
namespace {

TEST(EnergyCsv, WritesCumulativeJoulesPerCategory) {
  EnergyAccount account(CostModel{}, BatteryParams{1.0});
  std::vector<EnergySample> samples;
  samples.push_back(account.sample(0));
  account.charge(0, radio_tx_usage(128 * 128 * 8));
  account.set_draw(0, Category::idle, "base", 1e-3);
  samples.push_back(account.sample(sim::kSecond / 2));
  std::ostringstream out;
  write_energy_csv(out, samples);
  EXPECT_EQ(out.str(),
            "time_ns,time_s,compute_j,sensing_j,radio_j,actuation_j,idle_j,total_j,battery_remaining_j\n"
            "0,0,0,0,0,0,0,0,1\n"
            "500000000,0.5,0,0,0.00131072,0,5e-04,0.00181072,0.99818928\n");
}

TEST(EnergyCsv, BatteryColumnIsEmptyForAnUnlimitedSupply) {
  EnergyAccount account{CostModel{}};
  const std::vector<EnergySample> samples = {account.sample(1)};
  std::ostringstream out;
  write_energy_csv(out, samples);
  EXPECT_EQ(out.str().substr(out.str().find('\n') + 1), "1,1e-09,0,0,0,0,0,0,\n");
}

TEST(FormatDouble, ShortestRoundTrip) {
  EXPECT_EQ(sim::format_number(1.31072e-3), "0.00131072");
  EXPECT_EQ(sim::format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(sim::format_number(-1.0), "-1");
}

}  // namespace
}  // namespace mite::energy
