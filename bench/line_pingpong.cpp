// What one cache line costs to move between the host's two cores (docs/performance.md, "What limits
// two threads on the shared scene"). Our two-thread step moves about a thousand lines a step
// between the cores (the slab both force lanes read, and its forces), so this is a host fact to
// record beside a two-thread measurement. (On one Zen 5 host it moved between 50 and 240 ns a
// hand-off within minutes, with the efficiency of short thread studies not following it.) Run it on
// a quiet machine: it spins on both cores. Two measurements, medians of ROUNDS:
//  - hand-off: a counter on one line, incremented by the two threads in turn; the time per
//    increment is one transfer's latency, with nothing to overlap it.
//  - block: one thread writes a block of KIB KiB, the other then sums it, in turn; the reader's
//    time per line is a transfer with the reads overlapped, as the pair loop's reads of the slab are.
//   line_pingpong [ROUNDS=7] [KIB=36]
#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "median.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct alignas(64) Line {
  std::atomic<long> turn{0};
};

// Seconds per increment of a counter the two threads take in turn.
double hand_off(long increments) {
  Line line;
  double seconds = 0.0;
#pragma omp parallel num_threads(2)
  {
    const long me = omp_get_thread_num();
    const auto t0 = Clock::now();
    for (long k = me; k < increments; k += 2) {
      while (line.turn.load(std::memory_order_acquire) != k) {
      }
      line.turn.store(k + 1, std::memory_order_release);
    }
    if (me == 0) seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return seconds / static_cast<double>(increments);
}

// Seconds per 64-byte line of a block written by thread 0, read by thread 0 itself and then by
// thread 1.
std::array<double, 2> block(std::size_t kib, int passes) {
  const std::size_t n = kib * 1024 / sizeof(double);
  std::vector<double> data(n, 1.0);
  Line line;
  double seconds[2] = {0.0, 0.0}, sink = 0.0;
#pragma omp parallel num_threads(2) reduction(+ : sink)
  {
    const long me = omp_get_thread_num();
    // Turns alternate: thread 0 writes the block on even turns, thread 1 reads it on odd ones.
    // Each thread waits only for its own turns, which the other cannot pass.
    for (long k = me; k < 2L * passes; k += 2) {
      while (line.turn.load(std::memory_order_acquire) != k) {
      }
      if (me == 0)
        for (std::size_t i = 0; i < n; ++i) data[i] = static_cast<double>(k + i);
      // Thread 0 reads what it has just written (its own cache), thread 1 what thread 0 wrote.
      const auto t0 = Clock::now();
      // One value a line, in four chains: the time is the lines' arrival, not the adds'.
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (std::size_t i = 0; i + 31 < n; i += 32) {
        s0 += data[i];
        s1 += data[i + 8];
        s2 += data[i + 16];
        s3 += data[i + 24];
      }
      sink += s0 + s1 + s2 + s3;
      seconds[me] += std::chrono::duration<double>(Clock::now() - t0).count();
      line.turn.store(k + 1, std::memory_order_release);
    }
  }
  if (sink == 0.0) std::printf(" ");  // keep the reads
  const double lines = static_cast<double>(kib) * 1024 / 64 * passes;
  return {seconds[0] / lines, seconds[1] / lines};
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 7;
  const long kib = argc > 2 ? std::atol(argv[2]) : 36;
  if (rounds < 1 || kib < 1) {
    std::fprintf(stderr, "usage: line_pingpong [ROUNDS >= 1] [KIB >= 1]\n");
    return 2;
  }
  std::vector<double> h, own, other;
  for (int r = 0; r < rounds; ++r) {
    h.push_back(hand_off(2'000'000));
    const auto b = block(static_cast<std::size_t>(kib), 2000);
    own.push_back(b[0]);
    other.push_back(b[1]);
    std::printf("round %d: hand-off %.1f ns; a line of the %ld KiB block read by its writer %.2f ns, "
                "by the other core %.2f ns\n",
                r + 1, 1e9 * h.back(), kib, 1e9 * b[0], 1e9 * b[1]);
  }
  std::printf("median of %d: hand-off %.1f ns; block line, own core %.2f ns, other core %.2f ns\n",
              rounds, 1e9 * median(h), 1e9 * median(own), 1e9 * median(other));
}
