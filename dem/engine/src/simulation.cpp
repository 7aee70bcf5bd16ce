#include "dem/engine/simulation.hpp"

#include "dem/engine/binary_io.hpp"
#include "dem/engine/verlet.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
    : Simulation(std::move(particles), ContactLaw(contact), settings) {}

Simulation::Simulation(Particles particles, const ContactLaw& law, SimulationSettings settings)
    : p_(std::move(particles)), law_(law), s_(settings) {
  const ContactParameters& contact = law_.parameters();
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
  const ContactLaw law(contact, law_.faults());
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
    vx[i] += half_kick(h, fx[i], im, gx);
    vy[i] += half_kick(h, fy[i], im, gy);
    vz[i] += half_kick(h, fz[i], im, gz);
    wx[i] += half_kick_spin(h, tx[i], ii);
    wy[i] += half_kick_spin(h, ty[i], ii);
    wz[i] += half_kick_spin(h, tz[i], ii);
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
      x[i] = drifted(x[i], dt, vx[i]);
      y[i] = drifted(y[i], dt, vy[i]);
      z[i] = drifted(z[i], dt, vz[i]);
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
      x[i] = drifted(x[i], dt, vx[i]);
      y[i] = drifted(y[i], dt, vy[i]);
      z[i] = drifted(z[i], dt, vz[i]);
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
    const double ax = half_kick(h, fx[k], im, gx), ay = half_kick(h, fy[k], im, gy), az = half_kick(h, fz[k], im, gz);
    const double bx = half_kick_spin(h, tx[k], ii), by = half_kick_spin(h, ty[k], ii), bz = half_kick_spin(h, tz[k], ii);
    const double ux = vx[i] + ax + ax, uy = vy[i] + ay + ay, uz = vz[i] + az + az;  // (v + a) + a
    vx[i] = ux; vy[i] = uy; vz[i] = uz;
    wx[i] = wx[i] + bx + bx; wy[i] = wy[i] + by + by; wz[i] = wz[i] + bz + bz;
    const double px = drifted(x[i], dt, ux), py = drifted(y[i], dt, uy), pz = drifted(z[i], dt, uz);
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

// ContactParameters as checkpoints store them (raw bytes, the layout they have always had). The
// five bytes after the tangential model once held verification faults; they are written as zero
// and a checkpoint with any of them set (written by a fault-injected run) is refused.
// The flag and the model are read as raw integers and checked: a byte that is not 0 or 1 read as
// a bool, or an out-of-range enum, would be undefined behaviour.
struct StoredContact {
  double collision_time, restitution, stiffness_ratio;
  std::uint8_t clamp_attraction;
  std::int32_t tangential;
  unsigned char retired_faults[5];
};
static_assert(sizeof(StoredContact) == 40);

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
  {
    StoredContact sc;
    std::memset(&sc, 0, sizeof sc);  // no stray padding bytes in the file
    const ContactParameters& cp = law_.parameters();
    sc.collision_time = cp.collision_time;
    sc.restitution = cp.restitution;
    sc.stiffness_ratio = cp.stiffness_ratio;
    sc.clamp_attraction = cp.clamp_attraction ? 1 : 0;
    sc.tangential = static_cast<std::int32_t>(cp.tangential);
    put(o, sc);
  }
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
  if (magic != kMagic) throw CheckpointError(CheckpointFault::foreign, "not a tumbler checkpoint (bad magic number)");
  // The near lists' histories belong to the state being replaced (and their pair indices to its
  // pair list): dropped, also if the read fails part-way.
  for (auto& lane : lanes_) lane.near_valid = false;
  for (auto* a : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx,
                  &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass, &p_.inv_mass,
                  &p_.inv_inertia})
    get_vec(in, *a);
  get_vec(in, p_.species);
  StoredContact sc{};
  get(in, sc);
  for (unsigned char b : sc.retired_faults)
    if (b != 0) throw CheckpointError(CheckpointFault::incompatible, "checkpoint written by a fault-injected verification run: refused");
  if (!(sc.collision_time > 0 && std::isfinite(sc.collision_time)) || !(sc.restitution > 0 && sc.restitution <= 1) ||
      !(sc.stiffness_ratio > 0 && std::isfinite(sc.stiffness_ratio)) || sc.clamp_attraction > 1 ||
      (sc.tangential != static_cast<std::int32_t>(TangentialModel::cundall_strack) &&
       sc.tangential != static_cast<std::int32_t>(TangentialModel::literal_sign)))
    binary::corrupt("contact parameters");
  ContactParameters cp;
  cp.collision_time = sc.collision_time;
  cp.restitution = sc.restitution;
  cp.stiffness_ratio = sc.stiffness_ratio;
  cp.clamp_attraction = sc.clamp_attraction != 0;
  cp.tangential = static_cast<TangentialModel>(sc.tangential);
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
  if (!(ss.dt > 0 && std::isfinite(ss.dt)) || !(ss.skin >= 0 && std::isfinite(ss.skin)) || ss.threads < 1 ||
      ss.threads > 1024 || !(ss.friction >= 0) || !(ss.friction_fixed >= 0) || !std::isfinite(norm(ss.gravity)))
    binary::corrupt("simulation settings");
  std::uint64_t nw = 0;
  get(in, nw);
  if (nw > 64) binary::corrupt(std::to_string(nw) + " walls");
  walls_.clear();
  for (std::uint64_t k = 0; k < nw; ++k) {
    std::uint8_t kind = 0;
    get(in, kind);
    if (kind > 1) binary::corrupt("wall kind " + std::to_string(kind));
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
  binary::get_flag(in, track_energy_);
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
      throw CheckpointError(CheckpointFault::incompatible, "checkpoint order section has version " + std::to_string(version) +
                               ", this build reads 1 to " + std::to_string(kOrderVersion));
    get(in, s_.resort_every);
    get(in, resorts_);
    get_vec(in, ids_);
    if (ids_.size() != p_.size()) binary::corrupt("particle ids");
    std::uint64_t split = kMedianSplit;
    if (version >= 2) get(in, split);
    if (split != kMedianSplit && split > p_.size()) binary::corrupt("lane split " + std::to_string(split));
    lane_split_ = static_cast<std::size_t>(split);
    check_loaded();
    if (version < 3) include_sentinel();
  } else {
    lane_split_ = kMedianSplit;
    s_.resort_every = 0;
    resorts_ = 0;
    ids_.resize(p_.size());
    for (std::size_t k = 0; k < ids_.size(); ++k) ids_[k] = static_cast<std::uint32_t>(k);
    check_loaded();
    include_sentinel();
  }
  get(in, magic);
  if (magic != kMagic) binary::corrupt("bad end marker");
  refresh_pair_constants();
}

// Every count and index a loaded state holds, before anything uses one: the arrays agree in
// length, pairs and wall candidates name particles and walls that exist (in the order the
// rebuild's merge needs), the ids are a permutation, and the state is finite.
void Simulation::check_loaded() const {
  using binary::corrupt;
  constexpr double kMaxCoordinate = 1e3;  // m: no scene is larger
  const std::size_t n = p_.size();
  if (n > UINT32_MAX) corrupt(std::to_string(n) + " particles");
  for (const auto* a : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx, &p_.fy,
                        &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.mass, &p_.inv_mass, &p_.inv_inertia, &x0_, &y0_, &z0_})
    if (a->size() != n) corrupt("particle arrays of different lengths");
  if (p_.species.size() != n || include_.size() != n || ids_.size() != n) corrupt("particle arrays of different lengths");
  // The wall's reference positions: set with its rotation, read (per particle) while it turns.
  if (!(ref_x_.empty() && ref_y_.empty() && ref_z_.empty() && fixed_omega_ == 0.0) &&
      (ref_x_.size() != n || ref_y_.size() != n || ref_z_.size() != n))
    corrupt("wall reference positions");
  for (std::size_t i = 0; i < n; ++i) {
    // A fixed particle has infinite mass and 1/m = 0; a free one finite positive values.
    const bool mass_ok = p_.inv_mass[i] == 0 ? p_.mass[i] == INFINITY && p_.inv_inertia[i] == 0
                                             : p_.mass[i] > 0 && std::isfinite(p_.mass[i]) && p_.inv_mass[i] > 0 &&
                                                   std::isfinite(p_.inv_mass[i]) && p_.inv_inertia[i] > 0 &&
                                                   std::isfinite(p_.inv_inertia[i]);
    if (!(p_.radius[i] > 0 && std::isfinite(p_.radius[i])) || !mass_ok)
      corrupt("particle " + std::to_string(i) + ": radius or mass");
    if (!std::isfinite(p_.x[i] + p_.y[i] + p_.z[i] + p_.vx[i] + p_.vy[i] + p_.vz[i] + p_.wx[i] + p_.wy[i] + p_.wz[i]))
      corrupt("particle " + std::to_string(i) + ": non-finite state");
    // The cell binning turns positions into integers: beyond this they would overflow.
    if (std::fabs(p_.x[i]) > kMaxCoordinate || std::fabs(p_.y[i]) > kMaxCoordinate || std::fabs(p_.z[i]) > kMaxCoordinate ||
        std::fabs(x0_[i]) > kMaxCoordinate || std::fabs(y0_[i]) > kMaxCoordinate || std::fabs(z0_[i]) > kMaxCoordinate)
      corrupt("particle " + std::to_string(i) + ": a position beyond " + std::to_string(kMaxCoordinate) + " m");
    if (include_[i] > 1) corrupt("particle " + std::to_string(i) + ": search flag");
  }
  std::vector<std::uint8_t> seen(n, 0);
  for (const std::uint32_t id : ids_) {
    if (id >= n || seen[id]) corrupt("particle ids are not a permutation");
    seen[id] = 1;
  }
  if (pair_history_.size() != pairs_.size()) corrupt("contact histories");
  for (const Vec3& h : pair_history_)
    if (!std::isfinite(h.x + h.y + h.z)) corrupt("a non-finite contact history");
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pairs_[k].i >= pairs_[k].j || pairs_[k].j >= n || (k > 0 && !(pairs_[k - 1] < pairs_[k])))
      corrupt("pair " + std::to_string(k));
  for (std::size_t k = 0; k < wall_candidates_.size(); ++k) {
    const WallCandidate& w = wall_candidates_[k];
    if (w.wall >= walls_.size() || w.i >= n || !std::isfinite(w.history.x + w.history.y + w.history.z))
      corrupt("wall contact of particle " + std::to_string(w.i));
    // Sorted by wall, then particle: the rebuild's merge and the lanes' runs assume it.
    if (k > 0 && std::pair(wall_candidates_[k - 1].wall, wall_candidates_[k - 1].i) >= std::pair(w.wall, w.i))
      corrupt("wall contacts out of order");
  }
  if (active_fixed_ > n) corrupt("active wall particles");
  if (!std::isfinite(time_) || !std::isfinite(fixed_omega_) || !std::isfinite(fixed_angle_)) corrupt("clocks");
}

}  // namespace dem
