// The step schedule of Simulation: run(), cut at the periodic re-sorts, and run_steps(), all the
// steps of one call in one parallel region on one or two threads (docs/performance.md, "How the
// fast path works"). On two threads a step has no barrier: each thread waits only for what the
// other publishes. Integration and forces are Simulation's own (simulation.cpp,
// simulation_forces.cpp); this file only orders them.
#include "dem/engine/simulation.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>
#include <utility>

#include <omp.h>

namespace dem {

namespace {
using Clock = std::chrono::steady_clock;
// Thread t's share [begin, end) of n items.
std::pair<std::size_t, std::size_t> share(std::size_t n, int t, int threads) {
  return {n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads),
          n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads)};
}
}  // namespace

void Simulation::run(std::uint64_t steps) {
  // run_steps(a) then run_steps(b) is run_steps(a + b) to the bit, so the re-sorts can cut the
  // run anywhere.
  const std::uint64_t every = s_.resort_every;
  while (steps > 0) {
    const std::uint64_t m = every > 0 ? std::min(steps, every - steps_ % every) : steps;
    run_steps(m);
    steps -= m;
    if (every > 0 && steps_ % every == 0) resort();
  }
}

void Simulation::run_steps(std::uint64_t steps) {
  // One parallel region for all the steps (waking threads costs more than a step's integration
  // in a VM), with two points a step where a thread waits for the other (after the drift, after
  // the forces) and a serial section only for the rare rebuild. The second half-kick of one step and the first half-kick and
  // drift of the next run in one pass per particle: the same operations per particle, in the
  // same order, as separate loops kick–drift–check–forces–kick, so the result does not depend on
  // the thread count (nor on the fusion).
  if (steps == 0) return;
  const int threads = observer_ ? 1 : std::max(1, s_.threads);
  const double dt = s_.dt, h = 0.5 * dt, omega = fixed_omega_;
  const std::size_t n = p_.size();
  // Each thread integrates a share of the free particles and a share of the trailing wall
  // particles (a rough wall's, appended after the bed), which cost far less: equal shares of
  // all slots would leave one thread all the free ones. Who integrates a particle changes no bit.
  // On as many threads as lanes, thread 0 integrates the particles below a cut and thread 1 the
  // rest. The cut starts at the lanes' split, so each thread's particles stay in its own cache
  // (their forces are in its lane's buffer). It then moves to where both threads end their
  // passes together: thread 1 also sums the slab above the split from thread 0's buffer, so
  // balance lies above the split.
  std::size_t n_lead = n;
  while (n_lead > 0 && p_.fixed(n_lead - 1)) --n_lead;
  const std::size_t lane_cut = std::min(resolved_lane_split(), n_lead);
  if (integration_cut_for_ != lane_cut || integration_cut_ > n_lead) {
    integration_cut_ = lane_cut;
    integration_cut_for_ = lane_cut;
  }
  // On two threads the step has no barrier: each thread waits only for what it reads. Thread t
  // publishes `forces` when its lane's sums are done and `passes` when its integration pass is;
  // it integrates first the particles the other lane does not read (outside its [lo, hi)), so that
  // a slower lane costs the other thread a wait only once that work is done. The cut of pass p
  // (the first drift is pass 0, the end of step s is pass s + 1) is at pass_cut[p % 2], written by
  // thread 0 before it publishes pass p - 1: both threads integrate pass p with the same cut.
  const bool p2p = threads == kLanes;
  static const std::uint32_t spin_limit = [] {
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    return policy && (std::string(policy) == "passive" || std::string(policy) == "PASSIVE") ? 0u : 1u << 17;
  }();
  struct alignas(64) Progress {
    std::atomic<std::uint64_t> forces{0}, passes{0};
  };
  std::array<Progress, kLanes> progress;
  std::array<std::size_t, 2> pass_cut{integration_cut_, integration_cut_};
  // Each thread's waits for the other's pass so far (one writer each), which steer the cut.
  struct alignas(64) WaitSlot {
    std::atomic<double> seconds{0.0};
  };
  std::array<WaitSlot, kLanes> balance_waits;
  const double limit2 = 0.25 * s_.skin * s_.skin;
  // 0.45, not 0.5: a margin far above rounding for the pairs left out at near_skin().
  const double near_limit2 = 0.45 * 0.45 * near_skin() * near_skin();
  prepare_lanes();
  moved_flags_.assign(static_cast<std::size_t>(threads), 0);
  // Near lists not built for the current pair list yet (after a rebuild or a new near skin).
  bool near_stale = false;
  for (const auto& lane : lanes_) near_stale |= !lane.near_valid;
  const bool timing = timing_;
  const double angle0 = fixed_angle_;
  // An exception must not leave a parallel region: it is kept, every thread stops at the same
  // check, and it is thrown again after the region. The rebuild's is written only inside the
  // single and the lanes' only before the thread publishes its forces, so every thread reads
  // the same value at each check.
  std::exception_ptr rebuild_failure, lane_failure;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const int other = 1 - t;  // p2p only
    const auto [bw, ew] = share(n - n_lead, t, nt);
    // The slots this thread integrates in a pass with the given cut: free ones, then its share
    // of the trailing wall particles.
    const auto own = [&, bw = bw, ew = ew](std::size_t cut) {
      using Range = std::pair<std::size_t, std::size_t>;
      const Range free = p2p ? Range{t == 0 ? 0 : cut, t == 0 ? cut : n_lead} : share(n_lead, t, nt);
      return std::array<Range, 2>{free, Range{n_lead + bw, n_lead + ew}};
    };
    // One pass over the thread's slots (kAll), or over the part the other lane does not read
    // (kOutside) or does (kInside).
    enum Part { kAll, kOutside, kInside };
    const auto pass = [&](Part part, std::size_t cut, bool finish, bool start, double a) {
      const double c = std::cos(a), s = std::sin(a);
      int moved = 0;
      const auto run = [&](std::size_t b, std::size_t e) {
        if (b < e) moved |= integrate(b, e, finish, start, h, dt, c, s, limit2, near_limit2);
      };
      for (const auto& [b, e] : own(cut)) {
        if (part == kAll) {
          run(b, e);
          continue;
        }
        const Lane& read = lanes_[static_cast<std::size_t>(other)];
        const std::size_t lo = std::clamp(read.lo, b, e), hi = std::clamp(read.hi, lo, e);
        if (part == kOutside) {
          run(b, lo);
          run(hi, e);
        } else {
          run(lo, hi);
        }
      }
      return moved;
    };
    const auto record_near_positions = [&](std::size_t cut) {
      for (const auto& [b, e] : own(cut)) {
        std::copy(p_.x.begin() + b, p_.x.begin() + e, x1_.begin() + b);
        std::copy(p_.y.begin() + b, p_.y.begin() + e, y1_.begin() + b);
        std::copy(p_.z.begin() + b, p_.z.begin() + e, z1_.begin() + b);
      }
    };
    double angle = angle0;  // every thread accumulates the same angle, step by step
    Clock::time_point tb{}, tc{}, td{};
    const auto sec = [](Clock::time_point x, Clock::time_point y) { return std::chrono::duration<double>(y - x).count(); };
    // This thread's time blocked at barriers, at waits for the other thread and at the serial
    // sections others run (timing on; one thread waits for no one).
    const bool time_waits = timing && nt > 1;
    double waited = 0.0, balance_waited = 0.0;
    const auto barrier = [&] {
      const auto w0 = time_waits ? Clock::now() : Clock::time_point{};
#pragma omp barrier
      if (time_waits) waited += sec(w0, Clock::now());
    };
    // Until the other thread's counter reaches v. It runs on its own core, so spin, as libgomp's
    // barriers do; yield after ~10^5 spins (a loaded machine, a preempted vCPU), or at once
    // with OMP_WAIT_POLICY=passive (README). balance: a wait that steers the cut.
    const auto wait_for = [&](const std::atomic<std::uint64_t>& counter, std::uint64_t v, bool balance) {
      if (counter.load(std::memory_order_acquire) >= v) return;
      const auto w0 = Clock::now();
      for (std::uint32_t spins = 0; counter.load(std::memory_order_acquire) < v; ++spins) {
        if (spins < spin_limit) {
#if defined(__x86_64__) || defined(__i386__)
          __builtin_ia32_pause();
#endif
        } else {
          std::this_thread::yield();
        }
      }
      const double w = sec(w0, Clock::now());
      if (time_waits) waited += w;
      if (balance) {
        balance_waited += w;
        balance_waits[static_cast<std::size_t>(t)].seconds.store(balance_waited, std::memory_order_relaxed);
      }
    };
    // Thread 0, every kBalanceSteps passes: the cut moves towards the thread that waited longer
    // for the other's pass since the last move (it has work to spare).
    constexpr std::uint64_t kBalanceSteps = 16;
    constexpr std::size_t kBalanceMove = 16;
    double seen0 = 0.0, seen1 = 0.0;
    const auto steered = [&](std::size_t cut) {
      const double w0 = balance_waits[0].seconds.load(std::memory_order_relaxed);
      const double w1 = balance_waits[1].seconds.load(std::memory_order_relaxed);
      if (w0 - seen0 > w1 - seen1) cut = std::min(n_lead, cut + kBalanceMove);
      else if (w1 - seen1 > w0 - seen0) cut = cut > kBalanceMove ? cut - kBalanceMove : 0;
      seen0 = w0;
      seen1 = w1;
      return cut;
    };
    // Ends pass p (its moved flags written): thread 0 first sets the cut of pass p + 1.
    const auto publish_pass = [&](std::uint64_t p) {
      if (!p2p) return;
      if (t == 0) pass_cut[(p + 1) % 2] = (p + 1) % kBalanceSteps == 0 ? steered(pass_cut[p % 2]) : pass_cut[p % 2];
      progress[static_cast<std::size_t>(t)].passes.store(p + 1, std::memory_order_release);
    };
    // Around a single: the time spent there less the time this thread ran its body.
    Clock::time_point s0{};
    double inside = 0.0;
    const auto single_begins = [&] {
      inside = 0.0;
      if (time_waits) s0 = Clock::now();
    };
    const auto single_ends = [&] {
      if (time_waits) waited += sec(s0, Clock::now()) - inside;
    };
    const auto ta = timing && t == 0 ? Clock::now() : Clock::time_point{};
    if (omega != 0.0) angle += omega * dt;
    std::size_t cut = pass_cut[0];  // the cut of this thread's last pass
    moved_flags_[static_cast<std::size_t>(t)] = static_cast<char>(pass(kAll, cut, false, true, angle));
    publish_pass(0);
    if (timing && t == 0) timers_.integrate += sec(ta, Clock::now());
    for (std::uint64_t step = 0; step < steps; ++step) {
      if (timing && t == 0) tb = Clock::now();
      const double waited_b = waited;
      // Every position of this step is final, and both threads' moved flags are written.
      if (p2p) wait_for(progress[static_cast<std::size_t>(other)].passes, step + 1, true);
      else barrier();
      int moved_any = 0;
      for (int k = 0; k < nt; ++k) moved_any |= moved_flags_[static_cast<std::size_t>(k)];
      const bool any = (moved_any & kMovedSkin) != 0;
      if (any) {  // the same on every thread
        // The rebuild: binning serial, the pair search in one part per thread, the rest serial.
        single_begins();
#pragma omp single
        {
          const auto i0 = Clock::now();
          try {
            part_pairs_.resize(static_cast<std::size_t>(nt));
            part_failures_.assign(static_cast<std::size_t>(nt), nullptr);
            rebuild_begin(angle);
          } catch (...) {
            rebuild_failure = std::current_exception();
          }
          inside = sec(i0, Clock::now());
        }
        single_ends();
        if (rebuild_failure) break;
        try {
          auto& part = part_pairs_[static_cast<std::size_t>(t)];
          cells_.find_part(s_.skin, t, nt, part);
          std::sort(part.begin(), part.end());
        } catch (...) {
          part_failures_[static_cast<std::size_t>(t)] = std::current_exception();
        }
        barrier();
        single_begins();
#pragma omp single
        {
          const auto i0 = Clock::now();
          try {
            for (const auto& f : part_failures_)
              if (f) std::rethrow_exception(f);
            rebuild_finish(nt);
          } catch (...) {
            rebuild_failure = std::current_exception();
          }
          inside = sec(i0, Clock::now());
        }
        single_ends();
        if (rebuild_failure) break;
      }
      // New near lists: each thread records where the particles of its last pass are (the near
      // check of its next drift reads them), before any lane's drift can move them.
      const bool new_near = (moved_any & kMovedNear) != 0 || near_stale || any;
      near_stale = false;
      if (new_near) record_near_positions(cut);
      if (timing && t == 0) tc = Clock::now();
      const double waited_c = waited;
      bool failed = false;  // this thread's lanes
      try {
        for (int l = t; l < kLanes; l += nt) run_lane(l, step + 1 == steps, new_near);
      } catch (...) {
        failed = true;
#pragma omp critical(dem_run_failure)
        if (!lane_failure) lane_failure = std::current_exception();
      }
      if (timing && t == 0) td = Clock::now();
      const double waited_d = waited;
      const bool last = step + 1 == steps;
      if (!last && omega != 0.0) angle += omega * dt;
      int moved = 0;
      cut = pass_cut[(step + 1) % 2];
      if (p2p) {
        progress[static_cast<std::size_t>(t)].forces.store(step + 1, std::memory_order_release);
        if (!failed) moved = pass(kOutside, cut, true, !last, angle);
        wait_for(progress[static_cast<std::size_t>(other)].forces, step + 1, false);
      } else {
        barrier();
      }
      if (lane_failure) break;
      // The lanes' totals are final and are not touched again before this thread's next pass.
      if (t == 0) finish_lanes();
      moved |= pass(p2p ? kInside : kAll, cut, true, !last, angle);
      if (!last) moved_flags_[static_cast<std::size_t>(t)] = static_cast<char>(moved);
      publish_pass(step + 1);
      if (timing && t == 0) {
        // Thread 0's own integration, rebuilds and lanes; its waits for the other threads apart.
        timers_.integrate += sec(td, Clock::now()) - (waited - waited_d);
        timers_.rebuild += sec(tb, tc) - (waited_c - waited_b);
        split_force_time(sec(tc, td));
        timers_.wait += waited - waited_b;
      }
    }
    barrier();  // the threads leave the loop at different times (or on a failure)
#pragma omp single
    {
      fixed_angle_ = angle;
      integration_cut_ = cut;
    }
    if (timing) {
#pragma omp critical(dem_step_timers)
      timers_.wait_threads += waited;
    }
  }
  if (rebuild_failure || lane_failure) lane_buffers_clean_ = false;  // they may hold partial sums
  if (rebuild_failure) std::rethrow_exception(rebuild_failure);
  if (lane_failure) std::rethrow_exception(lane_failure);
  for (std::uint64_t step = 0; step < steps; ++step) time_ += dt;
  steps_ += steps;
}

}  // namespace dem
