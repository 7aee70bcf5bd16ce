#include "dem/simulation.hpp"

#include "dem/binary_io.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <istream>
#include <ostream>
#include <string>
#include <thread>
#include <unordered_set>
#include <utility>

#include <omp.h>

namespace dem {

namespace {
using Clock = std::chrono::steady_clock;
std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

Simulation::Simulation(Particles particles, const ContactParameters& contact,
                       SimulationSettings settings)
    : p_(std::move(particles)), law_(contact), s_(settings) {
  const double bound = law_.stable_time_step();
  if (!(s_.dt > 0.0) || !std::isfinite(s_.dt))
    throw std::invalid_argument("dt = " + fmt(s_.dt) + " s: must be > 0");
  if (s_.dt > bound)
    throw std::invalid_argument(
        "dt = " + fmt(s_.dt) + " s exceeds the stable bound of velocity Verlet for this contact "
        "law, dt_max = " + fmt(bound) + " s = collision_time/" +
        fmt(contact.collision_time / bound) + " (collision_time = " + fmt(contact.collision_time) +
        " s, e = " + fmt(contact.restitution) + "); use collision_time/dt >= " +
        fmt(contact.collision_time / bound));
  if (!(s_.skin >= 0.0))
    throw std::invalid_argument("skin = " + fmt(s_.skin) + " m: must be >= 0");
  if (!(s_.near_skin_share > 0.0 && s_.near_skin_share <= 1.0))
    throw std::invalid_argument("near_skin_share = " + fmt(s_.near_skin_share) + ": must be in (0, 1]");
  ids_.resize(p_.size());
  for (std::size_t k = 0; k < ids_.size(); ++k) ids_[k] = static_cast<std::uint32_t>(k);
  rebuild();
  compute_forces();
}

std::size_t Simulation::add_wall(const Wall& w) {
  walls_.push_back(w);
  rebuild();
  compute_forces();
  return walls_.size() - 1;
}

void Simulation::mark_active_fixed() {
  // A fixed particle takes part only if a free particle lies in its cell neighbourhood (cells
  // one interaction range wide): until the next rebuild nothing moves more than skin/2, so no
  // contact is missed, and the rest of a rough wall costs nothing.
  const std::size_t n = p_.size();
  include_.assign(n, 1);
  active_fixed_ = 0;
  bool any_fixed = false;
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    any_fixed = any_fixed || p_.fixed(i);
    rmax = std::max(rmax, p_.radius[i]);
  }
  if (!any_fixed) return;
  const double w = 2.0 * rmax + s_.skin;
  auto cell = [&](double v) { return static_cast<long>(std::floor(v / w)); };
  std::unordered_set<std::uint64_t> occupied;
  for (std::size_t i = 0; i < n; ++i)
    if (!p_.fixed(i)) occupied.insert(sparse_cell_key(cell(p_.x[i]), cell(p_.y[i]), cell(p_.z[i])));
  for (std::size_t i = 0; i < n; ++i) {
    if (!p_.fixed(i)) continue;
    const long cx = cell(p_.x[i]), cy = cell(p_.y[i]), cz = cell(p_.z[i]);
    bool near = false;
    for (long a = -1; a <= 1 && !near; ++a)
      for (long b = -1; b <= 1 && !near; ++b)
        for (long c = -1; c <= 1 && !near; ++c) near = occupied.count(sparse_cell_key(cx + a, cy + b, cz + c)) > 0;
    include_[i] = near ? 1 : 0;
    active_fixed_ += near ? 1 : 0;
  }
  include_sentinel();
}

void Simulation::include_sentinel() {
  if (fixed_omega_ == 0.0) return;  // resting wall particles never move: nothing to bound
  std::size_t far = p_.size();
  double rho2 = -1.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.fixed(i) && !include_[i] && p_.y[i] * p_.y[i] + p_.z[i] * p_.z[i] > rho2) {
      far = i;
      rho2 = p_.y[i] * p_.y[i] + p_.z[i] * p_.z[i];
    }
  if (far < p_.size()) include_[far] = 1;
}

void Simulation::rebuild() {
  rebuild_begin(fixed_angle_);
  part_pairs_.resize(1);
  cells_.find_part(s_.skin, 0, 1, part_pairs_[0]);
  std::sort(part_pairs_[0].begin(), part_pairs_[0].end());
  rebuild_finish(1);
}

void Simulation::rebuild_begin(double angle) {
  ++rebuilds_;
  if (fixed_omega_ != 0.0) place_fixed(angle);  // those left unplaced since the last rebuild
  mark_active_fixed();
  cells_.bin(p_, s_.skin, &include_);
}

void Simulation::rebuild_finish(int parts) {
  // The parts' pairs (each sorted by its thread), merged: the canonical order, whatever the
  // number of parts (pairs are unique, so the order is total).
  scratch_pairs_.clear();
  for (int k = 0; k < parts; ++k) {
    const auto mid = static_cast<std::ptrdiff_t>(scratch_pairs_.size());
    scratch_pairs_.insert(scratch_pairs_.end(), part_pairs_[static_cast<std::size_t>(k)].begin(),
                          part_pairs_[static_cast<std::size_t>(k)].end());
    std::inplace_merge(scratch_pairs_.begin(), scratch_pairs_.begin() + mid, scratch_pairs_.end());
  }
  // Pairs: carry each history over by pair identity (both lists are sorted).
  store_near_history();
  std::vector<Vec3> history(scratch_pairs_.size());
  for (std::size_t a = 0, b = 0; a < scratch_pairs_.size() && b < pairs_.size();) {
    if (pairs_[b] < scratch_pairs_[a]) ++b;
    else if (scratch_pairs_[a] < pairs_[b]) ++a;
    else history[a++] = pair_history_[b++];
  }
  // Pairs of two fixed particles never interact.
  std::size_t kept = 0;
  for (std::size_t a = 0; a < scratch_pairs_.size(); ++a) {
    const auto [i, j] = scratch_pairs_[a];
    if (p_.fixed(i) && p_.fixed(j)) continue;
    scratch_pairs_[kept] = scratch_pairs_[a];
    history[kept++] = history[a];
  }
  scratch_pairs_.resize(kept);
  history.resize(kept);
  std::swap(pairs_, scratch_pairs_);
  pair_history_ = std::move(history);

  // Wall candidates: free particles within the skin of each wall.
  std::vector<WallCandidate> cand;
  for (std::uint32_t k = 0; k < walls_.size(); ++k)
    for (std::uint32_t i = 0; i < p_.size(); ++i)
      if (!p_.fixed(i) && touch(walls_[k], p_.position(i), p_.radius[i] + s_.skin))
        cand.push_back({k, i, {}});
  for (std::size_t a = 0, b = 0; a < cand.size() && b < wall_candidates_.size();) {
    const auto& o = wall_candidates_[b];
    const auto& c = cand[a];
    if (o.wall < c.wall || (o.wall == c.wall && o.i < c.i)) ++b;
    else if (c.wall < o.wall || c.i < o.i) ++a;
    else cand[a++].history = wall_candidates_[b++].history;
  }
  wall_candidates_ = std::move(cand);
  refresh_pair_constants();
  x0_ = p_.x;
  y0_ = p_.y;
  z0_ = p_.z;
}

void Simulation::set_cost_settings(double skin, int threads) {
  if (!(skin >= 0.0)) throw std::invalid_argument("skin = " + fmt(skin) + " m: must be >= 0");
  s_.threads = threads;
  if (skin == s_.skin) return;
  s_.skin = skin;
  rebuild();
}

void Simulation::set_near_skin_share(double share) {
  if (!(share > 0.0 && share <= 1.0))
    throw std::invalid_argument("near_skin_share = " + fmt(share) + ": must be in (0, 1]");
  s_.near_skin_share = share;
  store_near_history();
  for (auto& lane : lanes_) lane.near_valid = false;
}

void Simulation::set_fixed_rotation(double omega_x) {
  fixed_omega_ = omega_x;
  fixed_angle_ = 0.0;
  ref_x_ = p_.x;
  ref_y_ = p_.y;
  ref_z_ = p_.z;
  place_fixed(fixed_angle_);
  rebuild();
  compute_forces();
}

void Simulation::place_fixed(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.fixed(i)) place_fixed_one(i, c, s);
}

void Simulation::place_fixed_one(std::size_t i, double c, double s) {
  const double y = c * ref_y_[i] - s * ref_z_[i], z = s * ref_y_[i] + c * ref_z_[i];
  p_.x[i] = ref_x_[i];
  p_.y[i] = y;
  p_.z[i] = z;
  p_.set_velocity(i, {0.0, -fixed_omega_ * z, fixed_omega_ * y});
  p_.set_spin(i, {fixed_omega_, 0.0, 0.0});
}

void Simulation::set_contact(const ContactParameters& contact, double dt) {
  const ContactLaw law(contact);
  if (!(dt > 0.0) || dt > law.stable_time_step())
    throw std::invalid_argument("dt = " + fmt(dt) + " s exceeds the stable bound dt_max = " +
                                fmt(law.stable_time_step()) + " s of the new contact law");
  law_ = law;
  s_.dt = dt;
  store_near_history();
  refresh_pair_constants();
  compute_forces();
}

namespace {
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
  // balance lies above the split (docs/performance.md, sessions 6 and 13).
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

namespace {
// Half a velocity Verlet kick of particles [b, e), all free (a plain loop, in SIMD lanes).
void half_kick_free(Particles& p, std::size_t b, std::size_t e, double h, const Vec3& g) {
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict inv_m = p.inv_mass.data();
  const double* __restrict inv_i = p.inv_inertia.data();
  const double gx = g.x, gy = g.y, gz = g.z;
  // GCC does not take __restrict on local pointers as proof of no aliasing; ivdep says it.
#pragma GCC ivdep
  for (std::size_t i = b; i < e; ++i) {
    const double im = inv_m[i], ii = inv_i[i];
    vx[i] += h * (fx[i] * im + gx);
    vy[i] += h * (fy[i] * im + gy);
    vz[i] += h * (fz[i] * im + gz);
    wx[i] += h * tx[i] * ii;
    wy[i] += h * ty[i] * ii;
    wz[i] += h * tz[i] * ii;
  }
}

// The same where some particles may be fixed (they keep their prescribed motion).
void half_kick_mixed(Particles& p, std::size_t b, std::size_t e, double h, const Vec3& g) {
  for (std::size_t i = b; i < e; ++i)
    if (p.inv_mass[i] != 0.0) half_kick_free(p, i, i + 1, h, g);
}

bool any_fixed(const Particles& p, std::size_t b, std::size_t e) {
  const double* __restrict inv_m = p.inv_mass.data();
  int any = 0;
  for (std::size_t i = b; i < e; ++i) any |= inv_m[i] == 0.0;
  return any != 0;
}
}  // namespace

int Simulation::drift(std::size_t b, std::size_t e, double dt, double fc, double fs, double limit2,
                      double near_limit2, bool fixed_here) {
  // Every particle drifts except the fixed ones of a rotating wall: those in the pair search are
  // placed on their circle (the others at the next rebuild); then the displacements since the
  // last rebuild and the last near build are checked. Without such particles in [b, e) the loop
  // has no branch (SIMD).
  double* __restrict x = p_.x.data();
  double* __restrict y = p_.y.data();
  double* __restrict z = p_.z.data();
  const double* __restrict vx = p_.vx.data();
  const double* __restrict vy = p_.vy.data();
  const double* __restrict vz = p_.vz.data();
  const double* __restrict x0 = x0_.data();
  const double* __restrict y0 = y0_.data();
  const double* __restrict z0 = z0_.data();
  const double* __restrict x1 = x1_.data();
  const double* __restrict y1 = y1_.data();
  const double* __restrict z1 = z1_.data();
  int moved = 0, near = 0;
  if (!(fixed_here && fixed_omega_ != 0.0)) {
#pragma GCC ivdep
    for (std::size_t i = b; i < e; ++i) {
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      z[i] += dt * vz[i];
      const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
      moved |= dx * dx + dy * dy + dz * dz > limit2;
      const double ex = x[i] - x1[i], ey = y[i] - y1[i], ez = z[i] - z1[i];
      near |= ex * ex + ey * ey + ez * ez > near_limit2;
    }
    return (moved ? kMovedSkin : 0) | (near ? kMovedNear : 0);
  }
  for (std::size_t i = b; i < e; ++i) {
    if (p_.fixed(i)) {
      if (include_[i]) place_fixed_one(i, fc, fs);  // the others wait for the next rebuild
    } else {
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      z[i] += dt * vz[i];
    }
    const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
    moved |= dx * dx + dy * dy + dz * dz > limit2;
    const double ex = x[i] - x1[i], ey = y[i] - y1[i], ez = z[i] - z1[i];
    near |= ex * ex + ey * ey + ez * ez > near_limit2;
  }
  return (moved ? kMovedSkin : 0) | (near ? kMovedNear : 0);
}

int Simulation::kick_kick_drift(std::size_t b, std::size_t e, double h, double dt, double limit2,
                                double near_limit2, const ForceRows& f) {
  // half_kick_free twice (the end of one step, the start of the next) and drift's free loop, in
  // one pass over free particles: the same operations per particle in the same order, so the
  // same bits, with the velocities and forces read once instead of three times. The forces are
  // read from f (particle i in row i - f.first).
  double* __restrict x = p_.x.data();
  double* __restrict y = p_.y.data();
  double* __restrict z = p_.z.data();
  double* __restrict vx = p_.vx.data();
  double* __restrict vy = p_.vy.data();
  double* __restrict vz = p_.vz.data();
  double* __restrict wx = p_.wx.data();
  double* __restrict wy = p_.wy.data();
  double* __restrict wz = p_.wz.data();
  const double* __restrict fx = f.fx;
  const double* __restrict fy = f.fy;
  const double* __restrict fz = f.fz;
  const double* __restrict tx = f.tx;
  const double* __restrict ty = f.ty;
  const double* __restrict tz = f.tz;
  const std::size_t r = f.first;
  const double* __restrict inv_m = p_.inv_mass.data();
  const double* __restrict inv_i = p_.inv_inertia.data();
  const double* __restrict x0 = x0_.data();
  const double* __restrict y0 = y0_.data();
  const double* __restrict z0 = z0_.data();
  const double* __restrict x1 = x1_.data();
  const double* __restrict y1 = y1_.data();
  const double* __restrict z1 = z1_.data();
  const double gx = s_.gravity.x, gy = s_.gravity.y, gz = s_.gravity.z;
  int moved = 0, near = 0;
#pragma GCC ivdep
  for (std::size_t i = b; i < e; ++i) {
    const double im = inv_m[i], ii = inv_i[i];
    const std::size_t k = i - r;
    const double ax = h * (fx[k] * im + gx), ay = h * (fy[k] * im + gy), az = h * (fz[k] * im + gz);
    const double bx = h * tx[k] * ii, by = h * ty[k] * ii, bz = h * tz[k] * ii;
    const double ux = vx[i] + ax + ax, uy = vy[i] + ay + ay, uz = vz[i] + az + az;  // (v + a) + a
    vx[i] = ux; vy[i] = uy; vz[i] = uz;
    wx[i] = wx[i] + bx + bx; wy[i] = wy[i] + by + by; wz[i] = wz[i] + bz + bz;
    const double px = x[i] + dt * ux, py = y[i] + dt * uy, pz = z[i] + dt * uz;
    x[i] = px; y[i] = py; z[i] = pz;
    const double dx = px - x0[i], dy = py - y0[i], dz = pz - z0[i];
    moved |= dx * dx + dy * dy + dz * dz > limit2;
    const double ex = px - x1[i], ey = py - y1[i], ez = pz - z1[i];
    near |= ex * ex + ey * ey + ez * ez > near_limit2;
  }
  return (moved ? kMovedSkin : 0) | (near ? kMovedNear : 0);
}

int Simulation::integrate(std::size_t b, std::size_t e, bool finish, bool start, double h,
                          double dt, double fc, double fs, double limit2, double near_limit2) {
  // In chunks that stay in L1: [reduce the lanes' forces, half kick] ends a step, [half kick,
  // drift, check] starts the next; per particle in that order, as in separate passes.
  constexpr std::size_t kChunk = 512;
  const Vec3 g = s_.gravity;
  int moved = 0;
  for (std::size_t c0 = b; c0 < e; c0 += kChunk) {
    const std::size_t c1 = std::min(e, c0 + kChunk);
    const bool fixed_here = any_fixed(p_, c0, c1);
    const auto kick = fixed_here ? half_kick_mixed : half_kick_free;
    if (finish && start && !fixed_here && fused_integration_) {
      // The chunk's forces stay in L1 and are not stored: p_'s force arrays are written where a
      // step ends without the next one starting (the last step of a run), which is where
      // anything outside the step reads them.
      alignas(64) double f[6][kChunk];
      const ForceRows rows{f[0], f[1], f[2], f[3], f[4], f[5], c0};
      reduce_forces(c0, c1, rows);
      moved |= kick_kick_drift(c0, c1, h, dt, limit2, near_limit2, rows);
      continue;
    }
    if (finish) {
      reduce_forces(c0, c1, particle_force_rows());
      kick(p_, c0, c1, h, g);
    }
    if (start) {
      kick(p_, c0, c1, h, g);
      moved |= drift(c0, c1, dt, fc, fs, limit2, near_limit2, fixed_here);
    }
  }
  return moved;
}

double Simulation::potential_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!p_.fixed(i)) e -= p_.mass[i] * dot(s_.gravity, p_.position(i));
  return e;
}

}  // namespace dem

// ---- checkpoints -------------------------------------------------------------------------
namespace dem {

namespace {
constexpr std::uint64_t kMagic = 0x31544b4843534454ULL;  // "TDSCHKT1"
// The extension before the end marker (absent from checkpoints written before the re-sort):
// version, resort_every, resorts, ids. Without it: ids in slot order, resort_every = 0, so an
// old run resumes exactly as the old code would have continued it.
constexpr std::uint64_t kOrderTag = 0x31445244524f5344ULL;  // "DSORDRD1"
// 2: + the lanes' split (1 had none: the median). 3: include_ holds the sentinel of the
// unplaced wall particles (in 1 and 2 every wall particle was placed at every step, so loading
// one adds it).
constexpr std::uint64_t kOrderVersion = 3;

// SimulationSettings as checkpoints before the re-sort stored it (raw bytes).
struct StoredSettings {
  double dt;
  Vec3 gravity;
  double friction, friction_fixed, skin;
  int threads;
};
static_assert(sizeof(StoredSettings) == 64);

using binary::get;
using binary::get_vec;
using binary::put;
using binary::put_vec;
}  // namespace

void Simulation::save(std::ostream& o) const {
  put(o, kMagic);
  for (const auto* a : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz,
                        &p_.fx, &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass,
                        &p_.inv_mass, &p_.inv_inertia})
    put_vec(o, *a);
  put_vec(o, p_.species);
  put(o, law_.parameters());
  put(o, StoredSettings{s_.dt, s_.gravity, s_.friction, s_.friction_fixed, s_.skin, s_.threads});
  put(o, static_cast<std::uint64_t>(walls_.size()));
  for (const auto& w : walls_) {
    put(o, static_cast<std::uint8_t>(w.index()));
    if (const auto* f = std::get_if<FlatWall>(&w)) put(o, *f);
    else put(o, std::get<SphereWall>(w));
  }
  put_vec(o, pairs_);
  put_vec(o, current_pair_history());
  put_vec(o, wall_candidates_);
  put_vec(o, x0_);
  put_vec(o, y0_);
  put_vec(o, z0_);
  put_vec(o, ref_x_);
  put_vec(o, ref_y_);
  put_vec(o, ref_z_);
  put_vec(o, include_);
  put(o, fixed_omega_);
  put(o, fixed_angle_);
  put(o, active_fixed_);
  put(o, track_energy_);
  put(o, ledger_);
  put(o, time_);
  put(o, steps_);
  put(o, rebuilds_);
  put(o, elastic_);
  put(o, max_overlap_);
  put(o, contacts_);
  put(o, kOrderTag);
  put(o, kOrderVersion);
  put(o, s_.resort_every);
  put(o, resorts_);
  put_vec(o, ids_);
  put(o, static_cast<std::uint64_t>(lane_split_));
  put(o, kMagic);
}

void Simulation::load(std::istream& in) {
  std::uint64_t magic = 0;
  get(in, magic);
  if (magic != kMagic) throw std::runtime_error("not a tumbler checkpoint (bad magic number)");
  // The near lists' histories belong to the state being replaced (and their pair indices to its
  // pair list): dropped, also if the read fails part-way.
  for (auto& lane : lanes_) lane.near_valid = false;
  for (auto* a : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx,
                  &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass, &p_.inv_mass,
                  &p_.inv_inertia})
    get_vec(in, *a);
  get_vec(in, p_.species);
  ContactParameters cp;
  get(in, cp);
  law_ = ContactLaw(cp);
  StoredSettings ss{};
  get(in, ss);
  s_ = SimulationSettings{};
  s_.dt = ss.dt;
  s_.gravity = ss.gravity;
  s_.friction = ss.friction;
  s_.friction_fixed = ss.friction_fixed;
  s_.skin = ss.skin;
  s_.threads = ss.threads;
  std::uint64_t nw = 0;
  get(in, nw);
  walls_.clear();
  for (std::uint64_t k = 0; k < nw; ++k) {
    std::uint8_t kind = 0;
    get(in, kind);
    if (kind == 0) {
      FlatWall f;
      get(in, f);
      walls_.push_back(f);
    } else {
      SphereWall sw;
      get(in, sw);
      walls_.push_back(sw);
    }
  }
  get_vec(in, pairs_);
  get_vec(in, pair_history_);
  get_vec(in, wall_candidates_);
  get_vec(in, x0_);
  get_vec(in, y0_);
  get_vec(in, z0_);
  get_vec(in, ref_x_);
  get_vec(in, ref_y_);
  get_vec(in, ref_z_);
  get_vec(in, include_);
  get(in, fixed_omega_);
  get(in, fixed_angle_);
  get(in, active_fixed_);
  get(in, track_energy_);
  get(in, ledger_);
  get(in, time_);
  get(in, steps_);
  get(in, rebuilds_);
  get(in, elastic_);
  get(in, max_overlap_);
  get(in, contacts_);
  if (binary::take_tag(in, kOrderTag)) {
    std::uint64_t version = 0;
    get(in, version);
    if (version < 1 || version > kOrderVersion)
      throw std::runtime_error("checkpoint order section has version " + std::to_string(version) +
                               ", this build reads 1 to " + std::to_string(kOrderVersion));
    get(in, s_.resort_every);
    get(in, resorts_);
    get_vec(in, ids_);
    if (ids_.size() != p_.size()) throw std::runtime_error("checkpoint is corrupt (particle ids)");
    std::uint64_t split = kMedianSplit;
    if (version >= 2) get(in, split);
    lane_split_ = static_cast<std::size_t>(split);
    if (version < 3) include_sentinel();
  } else {
    include_sentinel();
    lane_split_ = kMedianSplit;
    s_.resort_every = 0;
    resorts_ = 0;
    ids_.resize(p_.size());
    for (std::size_t k = 0; k < ids_.size(); ++k) ids_[k] = static_cast<std::uint32_t>(k);
  }
  get(in, magic);
  if (magic != kMagic) throw std::runtime_error("checkpoint is corrupt (bad end marker)");
  refresh_pair_constants();
}

}  // namespace dem
