// Standard normals for camera noise: one per pixel, 16384 per 128x128 frame. The polar method
// (RandomStream::fill_normal, what render/noise.cpp uses) against the ziggurat
// (sim/normal_ziggurat.hpp).
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/normal_ziggurat.hpp"
#include "sim/random.hpp"

using namespace mite::sim;

namespace {
constexpr std::size_t kFramePixels = 128 * 128;
}

static void BM_FillNormalPolar(benchmark::State& state) {
  RandomStream stream(1, "bench/normal");
  std::vector<double> out(kFramePixels);
  for (auto _ : state) {
    stream.fill_normal(out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(out.size()));
}
BENCHMARK(BM_FillNormalPolar)->Unit(benchmark::kMicrosecond);

static void BM_FillNormalZiggurat(benchmark::State& state) {
  RandomStream stream(1, "bench/normal");
  std::vector<double> out(kFramePixels);
  for (auto _ : state) {
    fill_normal_ziggurat(stream, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(out.size()));
}
BENCHMARK(BM_FillNormalZiggurat)->Unit(benchmark::kMicrosecond);
