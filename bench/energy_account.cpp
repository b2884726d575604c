// What the runner pays per event for energy bookkeeping: a priced charge, a draw change, and
// re-predicting the depletion time after it.
#include <benchmark/benchmark.h>

#include <string>

#include "energy/account.hpp"
#include "energy/draw.hpp"

namespace {

using namespace mite;

void BM_ChargeUsage(benchmark::State& state) {
  energy::EnergyAccount account(energy::CostModel{}, energy::BatteryParams{1000.0});
  const energy::Usage usage = energy::compute_usage("classifier", energy::Precision::int8, 782'368);
  sim::Time now = 0;
  for (auto _ : state) {
    now += 1'000;
    benchmark::DoNotOptimize(account.charge(now, usage));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ChargeUsage);

void BM_SetDrawAndPredictDepletion(benchmark::State& state) {
  const auto draws = static_cast<int>(state.range(0));
  energy::EnergyAccount account(energy::CostModel{}, energy::BatteryParams{1000.0});
  for (int i = 0; i < draws; ++i)
    account.set_draw(0, energy::Category::actuation, "leg" + std::to_string(i), 1e-6 * (i + 1));
  sim::Time now = 0;
  double watts = 1e-6;
  for (auto _ : state) {
    now += 1'000'000;
    watts = watts > 1e-3 ? 1e-6 : watts * 1.5;
    account.set_draw(now, energy::Category::actuation, "leg0", watts);
    benchmark::DoNotOptimize(account.depletion_time());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SetDrawAndPredictDepletion)->Arg(1)->Arg(6)->Arg(24);

}  // namespace
