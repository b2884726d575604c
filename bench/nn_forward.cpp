// MicroBotNet x0.32 forward at batch 1 on one core, a training step, and a plain GEMM baseline
// so both can be read as a fraction of what this machine's GEMM reaches.
#include <benchmark/benchmark.h>

#include "autonomy/classify/models.hpp"
#include "autonomy/nn/gemm.hpp"
#include "autonomy/nn/memory.hpp"
#include "autonomy/nn/parallel.hpp"
#include "autonomy/nn/quantize.hpp"

namespace {

using mite::classify::ModelSpec;
using mite::nn::Mode;
using mite::nn::Tensor;

Tensor test_input(const mite::nn::Shape& shape) {
  mite::sim::RandomStream random(1, "bench/input");
  Tensor x(shape);
  for (std::int64_t i = 0; i < x.numel(); ++i) x[i] = static_cast<float>(random.uniform(-1, 1));
  return x;
}

// GFLOP/s counts 2 FLOPs per multiply-accumulate, comparable with BM_Gemm's figure.
void report_macs(benchmark::State& state, std::int64_t macs_per_iteration) {
  state.counters["GMAC/s"] = benchmark::Counter(static_cast<double>(macs_per_iteration) * 1e-9,
                                                benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * static_cast<double>(macs_per_iteration) * 1e-9,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_MicroBotNetForward(benchmark::State& state) {
  ModelSpec spec;
  spec.input_channels = state.range(0);
  auto model = mite::classify::build_initialised_model(spec, 1);
  const bool folded = state.range(1) != 0;
  if (folded) model->fold_batchnorm();
  const Tensor x = test_input(mite::classify::input_shape(spec));
  for (auto _ : state) {
    Tensor y = model->forward(x, folded ? Mode::inference : Mode::eval);
    benchmark::DoNotOptimize(y.data());
  }
  report_macs(state, mite::nn::count_model(*model, x.shape()).macs);
}
// Args: input channels, BN folded (inference) or not (eval, keeping activations).
BENCHMARK(BM_MicroBotNetForward)->Args({3, 1})->Args({1, 1})->Args({3, 0})->Unit(benchmark::kMicrosecond);

void BM_MicroBotNetForwardInt8(benchmark::State& state) {
  ModelSpec spec;
  spec.input_channels = 1;
  auto model = mite::classify::build_initialised_model(spec, 1);
  const Tensor x = test_input(mite::classify::input_shape(spec));
  mite::nn::quantize_int8(*model, {test_input(mite::classify::input_shape(spec, 16))});
  for (auto _ : state) {
    Tensor y = model->forward(x, Mode::inference);
    benchmark::DoNotOptimize(y.data());
  }
  report_macs(state, mite::nn::count_model(*model, x.shape()).macs);
}
BENCHMARK(BM_MicroBotNetForwardInt8)->Unit(benchmark::kMicrosecond);

void BM_MicroBotNetTrainStep(benchmark::State& state) {
  ModelSpec spec;
  spec.input_channels = 1;
  auto model = mite::classify::build_initialised_model(spec, 1);
  const std::int64_t batch = state.range(0);
  mite::nn::set_thread_count(static_cast<int>(state.range(1)));
  mite::nn::retain_freed_memory();  // as train_classifier does
  const Tensor x = test_input(mite::classify::input_shape(spec, batch));
  const Tensor grad(mite::nn::Shape{batch, 10}, 0.01f);
  for (auto _ : state) {
    mite::nn::zero_gradients(*model);
    Tensor y = model->forward(x, Mode::train);
    Tensor g = model->backward(grad);
    benchmark::DoNotOptimize(g.data());
  }
  mite::nn::set_thread_count(1);
  // Backward does two products per forward MAC (input and weight gradients): 3x forward MACs.
  report_macs(state, 3 * batch * mite::nn::count_model(*model, mite::classify::input_shape(spec)).macs);
  state.counters["images/s"] =
      benchmark::Counter(static_cast<double>(batch), benchmark::Counter::kIsIterationInvariantRate);
}
// Args: batch, threads. Wall-clock rates: with threads, CPU time would hide the speed-up.
BENCHMARK(BM_MicroBotNetTrainStep)->Args({64, 1})->Args({128, 1})->Args({128, 2})->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_Gemm(benchmark::State& state) {
  const std::int64_t n = state.range(0);
  const Tensor a = test_input({n, n}), b = test_input({n, n});
  Tensor c({n, n});
  for (auto _ : state) {
    mite::nn::gemm(false, false, n, n, n, a.data(), b.data(), c.data(), false);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * static_cast<double>(n * n * n) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Gemm)->Arg(64)->Arg(256)->Arg(512)->Unit(benchmark::kMicrosecond);

}  // namespace
