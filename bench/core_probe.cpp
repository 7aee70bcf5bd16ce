// Are the host's two vCPUs two cores, or two hyperthreads of one (docs/performance.md, its
// opening paragraph; "How to reproduce each number": host probes)? A VM's lscpu says "1 thread
// per core" either way. Each thread runs the same fixed work, once alone and once beside the
// other; efficiency = T(1 thread) / T(2 threads).
// Ten independent AVX2 multiply-add chains keep a core's FMA units busy: two hyperthreads of one
// core share those units, so there the pair takes twice as long (efficiency ~0.5). One dependent
// chain leaves the units mostly idle, waiting on latency, so it runs side by side at ~1 either way
// (as lockstep_floor's compute phases do: they cannot tell the two cases apart).
//   core_probe [ROUNDS=6] [ITERATIONS=1e8]
#include <immintrin.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <initializer_list>

namespace {

// Ten chains: throughput-bound.
__attribute__((noinline)) double ten_chains(long iterations) {
  const __m256d m = _mm256_set1_pd(0.999999), c = _mm256_set1_pd(1e-7);
  __m256d a[10];
  for (int k = 0; k < 10; ++k) a[k] = _mm256_set1_pd(1.0 + k);
  for (long it = 0; it < iterations; ++it)
#pragma GCC unroll 10
    for (int k = 0; k < 10; ++k) a[k] = _mm256_fmadd_pd(a[k], m, c);
  __m256d s = a[0];
  for (int k = 1; k < 10; ++k) s = _mm256_add_pd(s, a[k]);
  return _mm256_cvtsd_f64(s);
}

// One chain with as many multiply-adds: latency-bound.
__attribute__((noinline)) double one_chain(long iterations) {
  const __m256d m = _mm256_set1_pd(0.999999), c = _mm256_set1_pd(1e-7);
  __m256d a = _mm256_set1_pd(1.0);
  for (long it = 0; it < 10 * iterations; ++it) a = _mm256_fmadd_pd(a, m, c);
  return _mm256_cvtsd_f64(a);
}

double timed(int threads, bool throughput, long iterations, double& sink) {
  const double t0 = omp_get_wtime();
  double sum = 0.0;
#pragma omp parallel num_threads(threads) reduction(+ : sum)
  sum += throughput ? ten_chains(iterations) : one_chain(iterations);
  sink += sum;  // keeps the work
  return omp_get_wtime() - t0;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 6;
  const long iterations = argc > 2 ? std::atol(argv[2]) : 100000000L;
  if (rounds < 1 || iterations < 1) {
    std::fprintf(stderr, "usage: core_probe [ROUNDS >= 1] [ITERATIONS >= 1]\n");
    return 2;
  }
  double sink = 0.0;
  for (int r = 1; r <= rounds; ++r)
    for (const bool throughput : {false, true}) {
      const double t1 = timed(1, throughput, iterations, sink);
      const double t2 = timed(2, throughput, iterations, sink);
      std::printf("round %d %-26s 1 thread %.3f s, 2 threads %.3f s, efficiency %.3f\n", r,
                  throughput ? "ten chains (throughput)" : "one chain (latency)", t1, t2, t1 / t2);
    }
  std::printf("(checksum %g)\n", sink);
  return 0;
}
