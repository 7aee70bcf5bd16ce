// The host's ceiling for two threads in lock step (docs/performance.md, "What limits two threads on
// the shared scene"). Both threads do the same fixed work between barriers, as the DEM's two force
// lanes and two integration shares do between the step's two barriers, but with nothing to balance:
// every phase is the same loop over the same number of elements of a private array. On an ideal
// machine the two threads then finish K phases in the time one thread takes for K phases, so
// efficiency = T(1 thread, K phases) / T(2 threads, K phases each) = 1. What is lost comes from the
// host: a vCPU descheduled for a while, another guest's load, a shared cache or frequency. The
// phases take from 25 µs to 2 ms; the DEM's phases on the shared scene are about 30 µs
// (integration) and 250 µs (forces) on two threads. Rounds alternate 1 and 2 threads; the table
// gives medians over rounds. KIB > 4 streams a private array of that size instead, in SIMD and
// without the chain: memory-bound work, as the DEM's is (its bed is 2.2 MB on the shared scene, the
// L2 512 KiB a core on Zen 3), to see what the shared L3 and memory take.
//   lockstep_floor [ROUNDS=7] [PHASES_MS=200] [KIB=4]   (PHASES_MS: wall time per measurement)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "median.hpp"

namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One unit of work: a pass over a private array. At 4 KiB (in L1) a chain of dependent
// multiply-adds that the compiler cannot drop: compute, not memory, so what is lost is the
// host's, not a cache's. Larger: independent updates, as fast as the caches deliver.
double pass(std::vector<double>& a, double carry, bool stream) {
  if (stream) {
    for (double& v : a) v = v * 0.999999 + 1e-9;
    return carry + a[0];
  }
  for (double& v : a) {
    v = v * 0.999999 + carry;
    carry = v * 1e-9;
  }
  return carry;
}

// K phases of `units` passes each; with two threads a barrier ends every phase.
double run(int threads, int phases, int units, std::size_t doubles) {
  double sink = 0.0;
  const auto t0 = Clock::now();
#pragma omp parallel num_threads(threads) reduction(+ : sink)
  {
    std::vector<double> a(doubles, 1.0);  // private to the thread
    const bool stream = doubles > 512;
    double carry = 0.0;
    for (int k = 0; k < phases; ++k) {
      for (int u = 0; u < units; ++u) carry = pass(a, carry, stream);
#pragma omp barrier
    }
    sink += carry;
  }
  const double t = seconds_since(t0);
  if (sink == -1.0) std::puts("");  // keeps the work observable
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 7;
  const double budget = (argc > 2 ? std::atof(argv[2]) : 200.0) * 1e-3;
  const long kib = argc > 3 ? std::atol(argv[3]) : 4;
  if (rounds < 1 || !(budget > 0.0) || kib < 4) {
    std::fprintf(stderr, "usage: lockstep_floor [ROUNDS >= 1] [PHASES_MS > 0] [KIB >= 4]\n");
    return 2;
  }
  const auto doubles = static_cast<std::size_t>(kib) * 1024 / sizeof(double);
  // Calibrate one unit on one thread.
  const int probe = std::max(4, static_cast<int>(2000 * 4 / kib));
  run(1, 1, probe, doubles);
  const double unit = run(1, 1, probe, doubles) / probe;
  std::printf("one unit (a pass over %ld KiB%s) = %.3g us; %d rounds of 1 and 2 threads alternating\n", kib,
              kib > 4 ? ", streamed" : ", a chain", unit * 1e6, rounds);
  std::printf("%10s %8s %12s %12s %12s %14s\n", "phase_us", "phases", "eff_median", "eff_min", "eff_max",
              "lost_us/phase");
  for (const double phase : {25e-6, 50e-6, 100e-6, 250e-6, 500e-6, 2000e-6}) {
    const int units = std::max(1, static_cast<int>(phase / unit + 0.5));
    const int phases = std::max(10, static_cast<int>(budget / phase));
    std::vector<double> eff, lost;
    for (int r = 0; r < rounds; ++r) {
      const double t1 = run(1, phases, units, doubles), t2 = run(2, phases, units, doubles);
      eff.push_back(t1 / t2);
      lost.push_back((t2 - t1) / phases);
    }
    std::printf("%10.0f %8d %12.3f %12.3f %12.3f %14.2f\n", units * unit * 1e6, phases, median(eff),
                *std::min_element(eff.begin(), eff.end()), *std::max_element(eff.begin(), eff.end()),
                median(lost) * 1e6);
  }
  return 0;
}
