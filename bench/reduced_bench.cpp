// Speed of the reduced model (docs/reduced-model.md §10): one default prediction on one core, and
// a sweep of 1000 closure predictions (curvature × surface drift) on 1 and on 2 threads.
// Run: reduced_bench --benchmark_min_time=0.5 (under the build lock on shared machines).
#include <benchmark/benchmark.h>

#include <atomic>

#include "reduced/closure.hpp"
#include "reduced/parallel.hpp"
#include "reduced/prediction.hpp"

namespace {

using namespace reduced;

void one_prediction(benchmark::State& state) {
  const Bed bed = make_bed(0.07, 0.3);
  const Transport t = closure_transport(bed, ClosureParameters{});
  PredictionSettings s;
  s.cells = static_cast<int>(state.range(0));
  Prediction p;
  for (auto _ : state) {
    p = predict(bed, t, 0.5, s);
    benchmark::DoNotOptimize(p.index_final);
  }
  state.counters["cvode_steps"] = static_cast<double>(p.transient.stats.steps);
}
BENCHMARK(one_prediction)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond);

void sweep_1000(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Bed bed = make_bed(0.07, 0.3);
  PredictionSettings s;
  s.keep_profiles = false;
  std::atomic<int> lsl{0};
  for (auto _ : state) {
    lsl = 0;
    parallel_for(1000, threads, [&](int k) {
      ClosureParameters p;
      p.curvature = 0.2 * (k % 40) / 39.0;
      p.surface_drift = 0.1 * (k / 40) / 24.0;
      const Prediction r = predict(bed, closure_transport(bed, p), 0.5, s);
      if (r.pattern == Pattern::LSL) ++lsl;
    });
  }
  state.counters["predictions_per_s"] =
      benchmark::Counter(1000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["LSL_share"] = lsl / 1000.0;
}
BENCHMARK(sweep_1000)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
