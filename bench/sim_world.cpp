// ODE step rate for the example worlds (bodies, obstacles and contacts of scenarios/examples).
#include <benchmark/benchmark.h>

#include <string>

#include "scenarios/config/load.hpp"
#include "sim/world.hpp"

using namespace mite;

static void BM_WorldStep_Example(benchmark::State& state, const std::string& file) {
  const auto config = scenarios::load_scenario_file(std::string(MITE_SOURCE_DIR) + "/scenarios/examples/" + file);
  for (auto _ : state) {
    state.PauseTiming();
    sim::World world(config.physics);
    for (const auto& o : config.obstacles) world.add_obstacle(o);
    for (const auto& r : config.robots) world.add_body(r.body);
    state.ResumeTiming();
    for (int i = 0; i < 1000; ++i) world.step();
    state.SetItemsProcessed(state.items_processed() + 1000);
  }
}
BENCHMARK_CAPTURE(BM_WorldStep_Example, tumble, std::string("tumble.json"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WorldStep_Example, slide, std::string("slide.json"))->Unit(benchmark::kMillisecond);

// Baseline: one body in free fall, no contacts: the fixed cost of an ODE step in this wrapper.
static void BM_WorldStep_OneFreeBody(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    sim::WorldParams p;
    p.ground = false;
    sim::World world(p);
    sim::BodySpec b;
    b.name = "b";
    world.add_body(b);
    state.ResumeTiming();
    for (int i = 0; i < 1000; ++i) world.step();
    state.SetItemsProcessed(state.items_processed() + 1000);
  }
}
BENCHMARK(BM_WorldStep_OneFreeBody)->Unit(benchmark::kMillisecond);
