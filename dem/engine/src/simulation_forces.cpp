// The force loop of Simulation: pair and wall contacts, split into fixed lanes.
//
// The arithmetic per contact is the one of ContactLaw::evaluate and is done in a canonical order
// (pairs sorted, lanes summed in lane order), so results do not depend on the thread count. What
// is constant between rebuilds (reduced mass, friction, which side is a wall particle) is worked
// out once per rebuild, beside the pair list; the loop itself reads everything through local
// pointers so the compiler keeps them in registers (docs/performance.md).
#include "dem/engine/simulation.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <memory>

#include "dem/engine/contact/energy.hpp"
#include "dem/engine/contact/kinematics.hpp"

namespace dem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

std::size_t Simulation::resolved_lane_split() const {
  if (lane_split_ != kMedianSplit) return lane_split_;
  std::size_t free_count = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) free_count += p_.fixed(i) ? 0 : 1;
  std::size_t split = 0;
  for (std::size_t seen = 0; split < p_.size() && seen < free_count / 2; ++split) seen += p_.fixed(split) ? 0 : 1;
  return split;
}

void Simulation::refresh_pair_constants() {
  const bool mass_fault = law_.faults().mass_not_reduced;
  pair_constants_.resize(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto [i, j] = pairs_[k];
    PairConstants& c = pair_constants_[k];
    c.m_eff = 1.0 / (p_.inv_mass[i] + p_.inv_mass[j]);
    if (mass_fault) c.m_eff = p_.fixed(i) ? p_.mass[j] : p_.mass[i];
    c.fixed_side = p_.fixed(i) ? 1 : p_.fixed(j) ? 2 : 0;
    c.mu = c.fixed_side ? s_.friction_fixed : s_.friction;
  }
  // The lanes split the particles, not the pair list: lane 0 takes the rows (the pairs (i, j)
  // and the wall contacts of i) with i below lane_split_ (until the first re-sort, the median
  // free particle), lane 1 the rest. The split never depends on the skin, so a listed pair that
  // does not touch adds nothing anywhere and the skin (and the rebuild times it sets) changes no
  // bit of the sums.
  const std::size_t split = resolved_lane_split();
  static_assert(kLanes == 2);
  const auto lane_of = [split](std::size_t i) { return i < split ? 0 : 1; };
  lanes_.resize(kLanes);
  const auto pair_cut = static_cast<std::size_t>(
      std::partition_point(pairs_.begin(), pairs_.end(), [&](const Pair& q) { return lane_of(q.i) == 0; }) -
      pairs_.begin());
  lanes_[0].pair_begin = 0;
  lanes_[0].pair_end = lanes_[1].pair_begin = pair_cut;
  lanes_[1].pair_end = pairs_.size();
  // New near lists before the next forces; until then the near check reads these.
  x1_ = p_.x;
  y1_ = p_.y;
  z1_ = p_.z;
  for (auto& lane : lanes_) {
    lane.near_valid = false;
    lane.wall_pairs = false;
    for (std::size_t k = lane.pair_begin; k < lane.pair_end && !lane.wall_pairs; ++k)
      lane.wall_pairs = pair_constants_[k].fixed_side != 0;
  }
  // Wall candidates are sorted by wall, then particle: each lane takes part of each wall's run.
  for (auto& lane : lanes_) lane.wall_runs.clear();
  const std::size_t nw = wall_candidates_.size();
  for (std::size_t k0 = 0; k0 < nw;) {
    std::size_t k1 = k0 + 1;
    while (k1 < nw && wall_candidates_[k1].wall == wall_candidates_[k0].wall) ++k1;
    std::size_t cut = k0;
    while (cut < k1 && lane_of(wall_candidates_[cut].i) == 0) ++cut;
    if (cut > k0) lanes_[0].wall_runs.push_back({k0, cut});
    if (k1 > cut) lanes_[1].wall_runs.push_back({cut, k1});
    k0 = k1;
  }
  // The range of particle indices each lane's contacts touch: the lane zeroes and fills only
  // that part of its buffer (the rest is +0), and the reduction reads only that part.
  for (auto& lane : lanes_) {
    std::size_t lo = p_.size(), hi = 0;
    for (std::size_t k = lane.pair_begin; k < lane.pair_end; ++k) {
      lo = std::min<std::size_t>(lo, pairs_[k].i);  // i < j
      hi = std::max<std::size_t>(hi, pairs_[k].j + 1);
    }
    for (const auto& [k0, k1] : lane.wall_runs)
      for (std::size_t k = k0; k < k1; ++k) {
        lo = std::min<std::size_t>(lo, wall_candidates_[k].i);
        hi = std::max<std::size_t>(hi, wall_candidates_[k].i + 1);
      }
    lane.lo = std::min(lo, hi);
    lane.hi = hi;
  }
}

std::array<Simulation::LaneLoad, 2> Simulation::lane_loads() const {
  static_assert(kLanes == 2);
  std::array<LaneLoad, 2> out{};
  for (std::size_t l = 0; l < lanes_.size() && l < 2; ++l) {
    const Lane& lane = lanes_[l];
    out[l].pairs = lane.pair_end - lane.pair_begin;
    out[l].near = lane.near.size();
    out[l].contacts = lane.contacts;
    out[l].lo = lane.lo;
    out[l].hi = lane.hi;
  }
  return out;
}

void Simulation::account(EnergyLedger& ledger, double m_eff, const Vec3& n, const Vec3& vel,
                         const Vec3& old_history, const ContactLaw::Output& out) const {
  const double vn = dot(vel, n);
  ledger.dashpot += dashpot_loss(law_.gamma(), m_eff, vn, s_.dt);
  ledger.friction += friction_loss(out.tangential_force, vel, vn, n, law_.tangential_stiffness(m_eff), out.history,
                                   old_history, s_.dt);
}

// One block of pair contacts, as structure of arrays over the contacts of the block: phase B fills
// it in SIMD lanes, phase C adds it up in pair order.
struct ContactBlock {
  static constexpr std::size_t kSize = 128;  // the touched arrays stay in L1 (512: −20 %)
  alignas(64) std::uint32_t pair[kSize];  // index into the pair list
  alignas(64) std::int32_t i[kSize], j[kSize];
  alignas(64) std::int32_t apart[kSize];  // 1: the pair does not touch (its results are not read)
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];     // on i (on j: the opposite)
  alignas(64) double tix[kSize], tiy[kSize], tiz[kSize];  // torque on i
  alignas(64) double tjx[kSize], tjy[kSize], tjz[kSize];  // torque on j
  alignas(64) double hx[kSize], hy[kSize], hz[kSize];     // the new ζ
  alignas(64) double elastic[kSize], overlap_rel[kSize];
  alignas(64) double dashpot[kSize], friction[kSize], wall_work[kSize], spring_lost[kSize];  // energy
  // What an observer is shown (verification only).
  alignas(64) double nx[kSize], ny[kSize], nz[kSize], overlap[kSize], velx[kSize], vely[kSize],
      velz[kSize], fn[kSize], ftx[kSize], fty[kSize], ftz[kSize];
};

// How many near pairs ahead the pair loop prefetches the far side's data (16 and 32: the same
// within noise at 10^5 particles).
constexpr std::size_t kPrefetchAhead = 16;

template <TangentialModel Model, bool Plain, bool Energy, bool Observe>
void Simulation::force_lane(Lane& out) {
  // Each lane accumulates into its own particle-major buffer (6 doubles a particle: one cache
  // line to update per contact side); each lane's share of the particles is fixed, so the sums
  // depend neither on how many threads run the lanes nor on the skin.
  double* __restrict F = out.force.data();
  const double* __restrict x = p_.x.data();
  const double* __restrict y = p_.y.data();
  const double* __restrict z = p_.z.data();
  const double* __restrict vx = p_.vx.data();
  const double* __restrict vy = p_.vy.data();
  const double* __restrict vz = p_.vz.data();
  const double* __restrict wx = p_.wx.data();
  const double* __restrict wy = p_.wy.data();
  const double* __restrict wz = p_.wz.data();
  const double* __restrict rad = p_.radius.data();
  const ContactLaw law = law_;
  const KernelConstants kc(law.parameters(), law.omega0_squared(), law.gamma(), law.faults());
  const double dt = s_.dt, ks_ratio = law.parameters().stiffness_ratio;
  const double w0sq = law.omega0_squared(), gamma = law.gamma();
  auto add_force = [F](std::uint32_t i, const Vec3& f, const Vec3& t) {
    double* a = F + 6 * static_cast<std::size_t>(i);
    a[0] += f.x; a[1] += f.y; a[2] += f.z;
    a[3] += t.x; a[4] += t.y; a[5] += t.z;
  };
  const bool wall_pairs = out.wall_pairs;
  // The elastic energy and the largest overlap are read only after the last step of a run():
  // worked out only then (loop-invariant, so the loops are unswitched).
  const bool diagnostics = out.diagnostics;
  const auto t_pairs = timing_ ? Clock::now() : Clock::time_point{};
  double elastic = 0.0, max_overlap = 0.0;
  std::size_t contacts = 0;
  if (!out.block) out.block = std::make_shared<ContactBlock>();
  // The buffer is +0 here: the reduction of the previous step zeroed what it read.
  ContactBlock& B = *out.block;

  // Only the near list's pairs: the others neither touch nor hold a history (build_near).
  const std::size_t n_near = out.near.size();
  const double* __restrict near_m_eff = out.near_m_eff.data();
  const double* __restrict near_mu = out.near_mu.data();
  const std::int32_t* __restrict near_fixed_side = out.near_fixed_side.data();
  double* __restrict near_hx = out.near_hx.data();
  double* __restrict near_hy = out.near_hy.data();
  double* __restrict near_hz = out.near_hz.data();
  const std::int32_t* __restrict near_i = out.near_i.data();
  const std::int32_t* __restrict near_j = out.near_j.data();
  // The near side i streams in order, which the hardware prefetches; the far side j jumps
  // about within a few slabs of the spatial order, 10 arrays at once, which it does not.
  const bool prefetch = prefetches();
  for (std::size_t b0 = 0; b0 < n_near; b0 += ContactBlock::kSize) {
    const std::size_t b1 = std::min(n_near, b0 + ContactBlock::kSize);
    const std::size_t n = b1 - b0;
    // A: the far sides of the pairs ahead, prefetched. Which pairs touch is worked out in B, in
    // SIMD lanes (a pair apart costs B a lane, but 9 in 10 near pairs touch, and a scalar test
    // cost more).
    if (prefetch) {
      for (std::size_t q = b0 + kPrefetchAhead; q < std::min(n_near, b1 + kPrefetchAhead); ++q) {
        const auto ja = static_cast<std::size_t>(near_j[q]);
        __builtin_prefetch(x + ja); __builtin_prefetch(y + ja); __builtin_prefetch(z + ja);
        __builtin_prefetch(rad + ja);
        __builtin_prefetch(vx + ja); __builtin_prefetch(vy + ja); __builtin_prefetch(vz + ja);
        __builtin_prefetch(wx + ja); __builtin_prefetch(wy + ja); __builtin_prefetch(wz + ja);
        __builtin_prefetch(F + 6 * ja, 1);
      }
    }
    // B: the contact law, several pairs at once (same arithmetic as ContactLaw::evaluate,
    // component by component); what it gives for a pair apart is not read. What belongs to the
    // pair (reduced mass, friction, history) it reads beside the near list, with vector loads.
    const std::int32_t* __restrict block_i = near_i + b0;
    const std::int32_t* __restrict block_j = near_j + b0;
    const double* __restrict block_m_eff = near_m_eff + b0;
    const double* __restrict block_mu = near_mu + b0;
    const std::int32_t* __restrict block_fixed_side = near_fixed_side + b0;
    double* __restrict block_hx = near_hx + b0;
    double* __restrict block_hy = near_hy + b0;
    double* __restrict block_hz = near_hz + b0;
#pragma GCC ivdep
    for (std::size_t c = 0; c < n; ++c) {
      const std::int32_t i = block_i[c], j = block_j[c];
      const Vec3 d{x[i] - x[j], y[i] - y[j], z[i] - z[j]};
      const double reach = rad[i] + rad[j];
      const double d2 = norm2(d);
      const bool apart = d2 >= reach * reach;
      B.apart[c] = apart ? 1 : 0;
      const double dist = std::sqrt(d2);
      const Vec3 nrm = d / dist;
      const double overlap = reach - dist;
      const double ai = contact_arm(rad[i], overlap), aj = contact_arm(rad[j], overlap);
      const Vec3 vi{vx[i], vy[i], vz[i]}, wi{wx[i], wy[i], wz[i]};
      const Vec3 vj{vx[j], vy[j], vz[j]}, wj{wx[j], wy[j], wz[j]};
      const Vec3 vel = pair_contact_velocity(vi, wi, ai, vj, wj, aj, nrm);
      const double m_eff = block_m_eff[c];
      const Vec3 old{block_hx[c], block_hy[c], block_hz[c]};
      const ContactKernelOut r = contact_kernel<Model, Plain>(kc, nrm.x, nrm.y, nrm.z, overlap, vel.x, vel.y,
                                                              vel.z, m_eff, block_mu[c], old.x, old.y, old.z, dt);
      // The history lives here until the near lists are built again (store_near_history): a
      // pair apart forgets it (+0), and with it the spring's energy, added up in C.
      block_hx[c] = apart ? 0.0 : r.hx;
      block_hy[c] = apart ? 0.0 : r.hy;
      block_hz[c] = apart ? 0.0 : r.hz;
      if constexpr (Energy) B.spring_lost[c] = spring_energy(ks_ratio * m_eff * w0sq, old);
      const Vec3 force{r.fx, r.fy, r.fz}, ft{r.tfx, r.tfy, r.tfz}, zeta{r.hx, r.hy, r.hz};
      const Vec3 arm_t = cross(nrm, ft);
      const Vec3 ti = -ai * arm_t, tj = -aj * arm_t;
      B.fx[c] = force.x; B.fy[c] = force.y; B.fz[c] = force.z;
      B.tix[c] = ti.x; B.tiy[c] = ti.y; B.tiz[c] = ti.z;
      B.tjx[c] = tj.x; B.tjy[c] = tj.y; B.tjz[c] = tj.z;
      const double kn = m_eff * w0sq;
      if (diagnostics) {
        B.elastic[c] = contact_elastic_energy(kn, ks_ratio, overlap, zeta);
        B.overlap_rel[c] = overlap / reach;
      }
      if constexpr (Energy) {
        const double vn = dot(vel, nrm);
        B.dashpot[c] = dashpot_loss(gamma, m_eff, vn, dt);
        B.friction[c] = friction_loss(ft, vel, vn, nrm, ks_ratio * m_eff * w0sq, zeta, old, dt);
        // A wall particle's contact point moves with the rigid wall: ω × r_c. Skipped in a lane
        // without wall particles (loop-invariant: the compiler unswitches it).
        if (wall_pairs) {
          const bool i_fixed = block_fixed_side[c] == 1;
          const double a = i_fixed ? ai : aj;
          const Vec3 vf = select(i_fixed, vi, vj), wf = select(i_fixed, wi, wj);
          const Vec3 vwall = surface_velocity(vf, wf, (i_fixed ? -a : a) * nrm);
          const Vec3 force_on_free = select(i_fixed, -force, force);
          B.wall_work[c] = wall_work(force_on_free, vwall, dt);
        }
      }
      if constexpr (Observe) {
        B.nx[c] = nrm.x; B.ny[c] = nrm.y; B.nz[c] = nrm.z; B.overlap[c] = overlap;
        B.velx[c] = vel.x; B.vely[c] = vel.y; B.velz[c] = vel.z; B.fn[c] = r.fn;
        B.ftx[c] = ft.x; B.fty[c] = ft.y; B.ftz[c] = ft.z;
      }
    }
    // C: the sums, in pair order, and the spring energy of the pairs that have just opened.
    std::size_t touching = 0;
    for (std::size_t c = 0; c < n; ++c) {
      const std::size_t q = b0 + c;
      if (B.apart[c]) {
        // +0 for a pair that held no history: the sum (never −0) keeps its bits.
        if constexpr (Energy) out.ledger.spring_lost += B.spring_lost[c];
        continue;
      }
      ++touching;
      const auto i = static_cast<std::uint32_t>(near_i[q]), j = static_cast<std::uint32_t>(near_j[q]);
      const Vec3 f{B.fx[c], B.fy[c], B.fz[c]};
      add_force(i, f, {B.tix[c], B.tiy[c], B.tiz[c]});
      add_force(j, -f, {B.tjx[c], B.tjy[c], B.tjz[c]});
      if (diagnostics) {
        elastic += B.elastic[c];
        max_overlap = std::max(max_overlap, B.overlap_rel[c]);
      }
      if constexpr (Energy) {
        out.ledger.dashpot += B.dashpot[c];
        out.ledger.friction += B.friction[c];
        if (wall_pairs && near_fixed_side[q]) out.ledger.wall_work += B.wall_work[c];
      }
      if constexpr (Observe)
        observer_->on_contact({false, i, j, {B.nx[c], B.ny[c], B.nz[c]}, B.overlap[c],
                               {B.velx[c], B.vely[c], B.velz[c]}, near_m_eff[q], B.fn[c], f,
                               {B.ftx[c], B.fty[c], B.ftz[c]}});
    }
    contacts += touching;
  }

  const auto t_walls = timing_ ? Clock::now() : Clock::time_point{};
  if (timing_) out.pair_seconds = std::chrono::duration<double>(t_walls - t_pairs).count();
  const bool wall_fault = law.faults().wall_velocity_ignored;
  const double* __restrict mass = p_.mass.data();
  WallCandidate* __restrict cand = wall_candidates_.data();
  // One wall contact as ContactLaw::evaluate and account() do it: any wall, any option.
  // A wall contact that has opened forgets its history (and its spring energy).
  auto drop_wall_history = [&](WallCandidate& c) {
    if (Energy && norm2(c.history) > 0.0)
      out.ledger.spring_lost += spring_energy(law.tangential_stiffness(mass[c.i]), c.history);
    c.history = {};
  };
  // The wall loops take the constants by value: captured by reference, dt and the rest become
  // addressable, and GCC then reloads them in pass B after each store and does not vectorize it.
  auto wall_contact = [=, this, &out, &elastic, &max_overlap, &contacts](std::size_t k) {
    auto& c = cand[k];
    const std::uint32_t i = c.i;
    const auto t = touch(walls_[c.wall], Vec3{x[i], y[i], z[i]}, rad[i]);
    if (!t) {
      drop_wall_history(c);
      return;
    }
    const double ai = contact_arm(rad[i], t->overlap);
    const Vec3 wall_v = wall_fault ? Vec3{} : t->wall_velocity;
    const Vec3 vel = wall_contact_velocity(Vec3{vx[i], vy[i], vz[i]}, Vec3{wx[i], wy[i], wz[i]}, ai, t->normal, wall_v);
    const double m_eff = mass[i];
    const auto res = law.evaluate({t->normal, t->overlap, vel, m_eff, t->friction}, c.history, dt);
    if constexpr (Energy) {
      account(out.ledger, m_eff, t->normal, vel, c.history, res);
      out.ledger.wall_work += wall_work(res.force, t->wall_velocity, dt);
    }
    c.history = res.history;
    add_force(i, res.force, -ai * cross(t->normal, res.tangential_force));
    const double kn = m_eff * w0sq;
    elastic += contact_elastic_energy(kn, ks_ratio, t->overlap, res.history);
    max_overlap = std::max(max_overlap, t->overlap / (2.0 * rad[i]));
    ++contacts;
    if constexpr (Observe)
      observer_->on_contact({true, i, c.wall, t->normal, t->overlap, vel, m_eff, res.normal_force,
                             res.force, res.tangential_force});
  };
  // The candidates of one sphere wall in blocks, as the pairs: (A) which touch (a wall contact
  // that has opened forgets its history), (B) touch() and the law in SIMD lanes, (C) the sums in
  // candidate order. The same arithmetic as wall_contact, expression by expression.
  auto sphere_wall_run = [=, this, &out, &elastic, &max_overlap, &contacts, &B](std::size_t k0, std::size_t k1,
                                                                               const SphereWall& sw) {
    const double cx = sw.centre.x, cy = sw.centre.y, cz = sw.centre.z, R = sw.radius;
    const double omega = sw.omega_x, mu = sw.friction;
    for (std::size_t b0 = k0; b0 < k1; b0 += ContactBlock::kSize) {
      const std::size_t b1 = std::min(k1, b0 + ContactBlock::kSize);
      const std::size_t n = b1 - b0;
      for (std::size_t c = 0; c < n; ++c) {
        B.pair[c] = static_cast<std::uint32_t>(b0 + c);
        B.i[c] = static_cast<std::int32_t>(cand[b0 + c].i);
      }
#pragma GCC ivdep
      for (std::size_t c = 0; c < n; ++c) {
        const std::uint32_t k = B.pair[c];
        const std::int32_t i = B.i[c];
        const Vec3 pos{x[i], y[i], z[i]};
        const Vec3 d = pos - Vec3{cx, cy, cz};
        const double dist = std::sqrt(norm2(d));
        const double overlap = dist + rad[i] - R;
        B.apart[c] = overlap <= 0.0 ? 1 : 0;
        const Vec3 nrm = -d / dist;
        const double ai = contact_arm(rad[i], overlap);
        const Vec3 cp = pos - ai * nrm;
        const Vec3 vwall = cross(Vec3{omega, 0.0, 0.0}, cp - Vec3{cx, cy, cz});
        const Vec3 vel = wall_contact_velocity(Vec3{vx[i], vy[i], vz[i]}, Vec3{wx[i], wy[i], wz[i]}, ai, nrm, vwall);
        const double m_eff = mass[i];
        const Vec3 old = cand[k].history;
        const ContactKernelOut r = contact_kernel<Model, Plain>(kc, nrm.x, nrm.y, nrm.z, overlap, vel.x, vel.y,
                                                                vel.z, m_eff, mu, old.x, old.y, old.z, dt);
        const Vec3 force{r.fx, r.fy, r.fz}, ft{r.tfx, r.tfy, r.tfz}, zeta{r.hx, r.hy, r.hz};
        const Vec3 torque = -ai * cross(nrm, ft);
        B.hx[c] = r.hx; B.hy[c] = r.hy; B.hz[c] = r.hz;
        B.fx[c] = force.x; B.fy[c] = force.y; B.fz[c] = force.z;
        B.tix[c] = torque.x; B.tiy[c] = torque.y; B.tiz[c] = torque.z;
        const double kn = m_eff * w0sq;
        if (diagnostics) {
          B.elastic[c] = contact_elastic_energy(kn, ks_ratio, overlap, zeta);
          B.overlap_rel[c] = overlap / (2.0 * rad[i]);
        }
        if constexpr (Energy) {
          const double vn = dot(vel, nrm);
          B.dashpot[c] = dashpot_loss(gamma, m_eff, vn, dt);
          B.friction[c] = friction_loss(ft, vel, vn, nrm, ks_ratio * m_eff * w0sq, zeta, old, dt);
          B.wall_work[c] = wall_work(force, vwall, dt);
        }
      }
      std::size_t touching = 0;
      for (std::size_t c = 0; c < n; ++c) {
        const std::uint32_t k = B.pair[c];
        if (B.apart[c]) {
          drop_wall_history(cand[k]);
          continue;
        }
        ++touching;
        cand[k].history = {B.hx[c], B.hy[c], B.hz[c]};
        if constexpr (Energy) {
          out.ledger.dashpot += B.dashpot[c];
          out.ledger.friction += B.friction[c];
          out.ledger.wall_work += B.wall_work[c];
        }
        add_force(cand[k].i, {B.fx[c], B.fy[c], B.fz[c]}, {B.tix[c], B.tiy[c], B.tiz[c]});
        if (diagnostics) {
          elastic += B.elastic[c];
          max_overlap = std::max(max_overlap, B.overlap_rel[c]);
        }
      }
      contacts += touching;
    }
  };
  for (const auto& [k0, k1] : out.wall_runs) {  // each a run of one wall's candidates
    const auto* sw = std::get_if<SphereWall>(&walls_[cand[k0].wall]);
    if (Plain && !Observe && !wall_fault && sw) {
      sphere_wall_run(k0, k1, *sw);
    } else {
      for (std::size_t k = k0; k < k1; ++k) wall_contact(k);
    }
  }
  out.elastic = elastic;
  out.max_overlap = max_overlap;
  out.contacts = contacts;
  if (timing_) out.wall_seconds = seconds_since(t_walls);
}

template <TangentialModel Model, bool Plain>
void Simulation::dispatch(Lane& lane) {
  if (observer_) track_energy_ ? force_lane<Model, Plain, true, true>(lane) : force_lane<Model, Plain, false, true>(lane);
  else track_energy_ ? force_lane<Model, Plain, true, false>(lane) : force_lane<Model, Plain, false, false>(lane);
}

void Simulation::prepare_lanes() {
  lanes_.resize(kLanes);
  for (auto& l : lanes_) {
    if (!lane_buffers_clean_ || l.force.size() != 6 * p_.size()) l.force.assign(6 * p_.size(), 0.0);
  }
  lane_buffers_clean_ = true;
  reset_lane_totals();
}

void Simulation::reset_lane_totals() {
  for (auto& l : lanes_) reset_lane_totals(l);
}

void Simulation::reset_lane_totals(Lane& l) {
  l.ledger = {};
  l.elastic = l.max_overlap = 0.0;
  l.contacts = 0;
  l.pair_seconds = l.wall_seconds = 0.0;
}

Simulation::ForceRows Simulation::particle_force_rows() {
  return {p_.fx.data(), p_.fy.data(), p_.fz.data(), p_.tx.data(), p_.ty.data(), p_.tz.data(), 0};
}

void Simulation::reduce_forces(std::size_t begin, std::size_t end, const ForceRows& out) {
  // F = lane 0's sum + lane 1's sum; outside a lane's range its sum is +0 (as a zeroed buffer),
  // written as + 0.0 so that the bits are those of adding a zeroed buffer (−0 + 0 = +0). What is
  // read is zeroed again for the next step. [begin, end) is cut where a lane's range starts or
  // ends, so that each piece is one plain loop.
  static_assert(kLanes == 2);
  Lane& L0 = lanes_[0];
  Lane& L1 = lanes_[1];
  double* __restrict B0 = L0.force.data();
  double* __restrict B1 = L1.force.data();
  double* __restrict fx = out.fx;
  double* __restrict fy = out.fy;
  double* __restrict fz = out.fz;
  double* __restrict tx = out.tx;
  double* __restrict ty = out.ty;
  double* __restrict tz = out.tz;
  const std::size_t r = out.first;  // particle i in row i - r
  auto clip = [&](std::size_t v) { return std::clamp(v, begin, end); };
  std::size_t cut[6] = {begin, end, clip(L0.lo), clip(L0.hi), clip(L1.lo), clip(L1.hi)};
  std::sort(cut, cut + 6);
  for (int s = 0; s < 5; ++s) {
    const std::size_t s0 = cut[s], s1 = cut[s + 1];
    if (s0 == s1) continue;
    const bool in0 = s0 >= L0.lo && s0 < L0.hi, in1 = s0 >= L1.lo && s0 < L1.hi;
    if (in0 && in1) {
#pragma GCC ivdep
      for (std::size_t i = s0; i < s1; ++i) {
        const double* a = B0 + 6 * i;
        const double* c = B1 + 6 * i;
        const std::size_t k = i - r;
        fx[k] = a[0] + c[0]; fy[k] = a[1] + c[1]; fz[k] = a[2] + c[2];
        tx[k] = a[3] + c[3]; ty[k] = a[4] + c[4]; tz[k] = a[5] + c[5];
      }
    } else if (in0 || in1) {
      const double* __restrict B = in0 ? B0 : B1;
#pragma GCC ivdep
      for (std::size_t i = s0; i < s1; ++i) {
        const double* a = B + 6 * i;
        const std::size_t k = i - r;
        fx[k] = a[0] + 0.0; fy[k] = a[1] + 0.0; fz[k] = a[2] + 0.0;
        tx[k] = a[3] + 0.0; ty[k] = a[4] + 0.0; tz[k] = a[5] + 0.0;
      }
    } else {
      for (std::size_t k = s0 - r; k < s1 - r; ++k) fx[k] = fy[k] = fz[k] = tx[k] = ty[k] = tz[k] = 0.0;
    }
    if (in0) std::fill(B0 + 6 * s0, B0 + 6 * s1, 0.0);
    if (in1) std::fill(B1 + 6 * s0, B1 + 6 * s1, 0.0);
  }
}

void Simulation::copy_near_history(const Lane& lane, std::vector<Vec3>& history) {
  if (!lane.near_valid) return;  // pair_history_ is the record already
  Vec3* __restrict h = history.data();
  for (std::size_t q = 0; q < lane.near.size(); ++q)
    h[lane.near[q]] = {lane.near_hx[q], lane.near_hy[q], lane.near_hz[q]};
}

void Simulation::store_near_history(Lane& lane) { copy_near_history(lane, pair_history_); }

void Simulation::store_near_history() {
  for (auto& lane : lanes_) store_near_history(lane);
}

std::vector<Vec3> Simulation::current_pair_history() const {
  std::vector<Vec3> h = pair_history_;
  for (const auto& lane : lanes_) copy_near_history(lane, h);
  return h;
}

void Simulation::build_near(int l) {
  // The lane's pairs that may touch before a particle has moved 0.45 near_skin() from where it
  // is now: those within near_skin() of touching, and any that holds a history (the force loop
  // drops it when the pair is apart, with its energy, as it did before near lists). A pair left
  // out gets closer by at most 0.9 near_skin() before the next build, so it stays apart and adds
  // nothing: the near lists change no bit.
  Lane& lane = lanes_[static_cast<std::size_t>(l)];
  store_near_history(lane);  // its pairs only: each lane's thread builds its own list
  const double* __restrict x = p_.x.data();
  const double* __restrict y = p_.y.data();
  const double* __restrict z = p_.z.data();
  const double* __restrict rad = p_.radius.data();
  const Pair* __restrict pairs = pairs_.data();
  const double* __restrict H = pair_history_.empty() ? nullptr : &pair_history_[0].x;
  const double skin = near_skin();
  lane.near.resize(lane.pair_end - lane.pair_begin);
  std::uint32_t* __restrict out = lane.near.data();
  std::size_t m = 0;
  for (std::size_t k = lane.pair_begin; k < lane.pair_end; ++k) {
    const auto [i, j] = pairs[k];
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double reach = rad[i] + rad[j] + skin;
    const double* h = H + 3 * k;
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(h[0]) | std::bit_cast<std::uint64_t>(h[1]) |
                               std::bit_cast<std::uint64_t>(h[2]);
    out[m] = static_cast<std::uint32_t>(k);
    m += (dx * dx + dy * dy + dz * dz < reach * reach) | (bits != 0) ? 1 : 0;
  }
  lane.near.resize(m);
  // What the pair loop reads of each near pair, in the near list's order.
  lane.near_i.resize(m);
  lane.near_j.resize(m);
  lane.near_m_eff.resize(m);
  lane.near_mu.resize(m);
  lane.near_fixed_side.resize(m);
  lane.near_hx.resize(m);
  lane.near_hy.resize(m);
  lane.near_hz.resize(m);
  const PairConstants* __restrict pc = pair_constants_.data();
  for (std::size_t q = 0; q < m; ++q) {
    const std::uint32_t k = out[q];
    lane.near_i[q] = static_cast<std::int32_t>(pairs[k].i);
    lane.near_j[q] = static_cast<std::int32_t>(pairs[k].j);
    lane.near_m_eff[q] = pc[k].m_eff;
    lane.near_mu[q] = pc[k].mu;
    lane.near_fixed_side[q] = pc[k].fixed_side;
    lane.near_hx[q] = H[3 * k];
    lane.near_hy[q] = H[3 * k + 1];
    lane.near_hz[q] = H[3 * k + 2];
  }
  lane.near_valid = true;
  // Both lanes build at the same step (one decision for all); the caller records where every
  // particle was then (x1_), each thread for its own particles in run_steps.
  if (l == 0) ++near_builds_;
}

void Simulation::run_lane(int l, bool diagnostics, bool new_near) {
  Lane& lane = lanes_[static_cast<std::size_t>(l)];
  if (new_near || !lane.near_valid) build_near(l);
  lane.diagnostics = diagnostics;
  reset_lane_totals(lane);  // by the lane's own thread: no serial section for it
  const bool plain = KernelConstants(law_.parameters(), 0.0, 0.0, law_.faults()).plain();
  if (law_.parameters().tangential == TangentialModel::cundall_strack)
    plain ? dispatch<TangentialModel::cundall_strack, true>(lane) : dispatch<TangentialModel::cundall_strack, false>(lane);
  else
    plain ? dispatch<TangentialModel::literal_sign, true>(lane) : dispatch<TangentialModel::literal_sign, false>(lane);
}

void Simulation::finish_lanes() {
  elastic_ = max_overlap_ = 0.0;
  contacts_ = 0;
  for (const auto& l : lanes_) {
    elastic_ += l.elastic;
    max_overlap_ = std::max(max_overlap_, l.max_overlap);
    contacts_ += l.contacts;
    ledger_.wall_work += l.ledger.wall_work;
    ledger_.dashpot += l.ledger.dashpot;
    ledger_.friction += l.ledger.friction;
    ledger_.spring_lost += l.ledger.spring_lost;
  }
}

void Simulation::split_force_time(double seconds) {
  // The loop's wall time, shared between pairs and walls by the lanes' own measures.
  double ps = 0.0, ws = 0.0;
  for (std::size_t k = 0; k < lanes_.size(); ++k) {
    ps += lanes_[k].pair_seconds;
    ws += lanes_[k].wall_seconds;
    timers_.lanes[k] += lanes_[k].pair_seconds + lanes_[k].wall_seconds;
  }
  const double wall_share = ps + ws > 0.0 ? ws / (ps + ws) : 0.0;
  timers_.walls += seconds * wall_share;
  timers_.forces += seconds * (1.0 - wall_share);
}

void Simulation::compute_forces() {
  // Outside step() (construction, new walls or contact law): forces only, no kick.
  const auto t_forces = timing_ ? Clock::now() : Clock::time_point{};
  const std::size_t n = p_.size();
  prepare_lanes();
  // Callers may have moved particles since the last step (tests place them by hand): new near
  // lists, so that the forces see every pair the pair list holds.
  x1_ = p_.x;
  y1_ = p_.y;
  z1_ = p_.z;
  for (int l = 0; l < kLanes; ++l) run_lane(l, true, true);
  reduce_forces(0, n, particle_force_rows());
  finish_lanes();
  if (timing_) split_force_time(seconds_since(t_forces));
}

}  // namespace dem
