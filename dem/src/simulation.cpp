#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace dem {

namespace {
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
  rebuild();
  compute_forces();
}

std::size_t Simulation::add_wall(const Wall& w) {
  walls_.push_back(w);
  rebuild();
  compute_forces();
  return walls_.size() - 1;
}

bool Simulation::needs_rebuild() const {
  const double limit2 = 0.25 * s_.skin * s_.skin;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double dx = p_.x[i] - x0_[i], dy = p_.y[i] - y0_[i], dz = p_.z[i] - z0_[i];
    if (dx * dx + dy * dy + dz * dz > limit2) return true;
  }
  return false;
}

void Simulation::rebuild() {
  ++rebuilds_;
  // Pairs: carry each history over by pair identity (both lists are sorted).
  cells_.find_pairs(p_, s_.skin, scratch_pairs_);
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
  x0_ = p_.x;
  y0_ = p_.y;
  z0_ = p_.z;
}

void Simulation::compute_forces() {
  const std::size_t n = p_.size();
  std::fill(p_.fx.begin(), p_.fx.end(), 0.0);
  std::fill(p_.fy.begin(), p_.fy.end(), 0.0);
  std::fill(p_.fz.begin(), p_.fz.end(), 0.0);
  std::fill(p_.tx.begin(), p_.tx.end(), 0.0);
  std::fill(p_.ty.begin(), p_.ty.end(), 0.0);
  std::fill(p_.tz.begin(), p_.tz.end(), 0.0);
  (void)n;
  const bool mass_fault = law_.parameters().faults.mass_not_reduced;
  const double ks_ratio = law_.parameters().stiffness_ratio;
  double elastic = 0.0, max_ratio = 0.0;
  std::size_t contacts = 0;

  auto add_force = [&](std::uint32_t i, const Vec3& f, const Vec3& t) {
    p_.fx[i] += f.x; p_.fy[i] += f.y; p_.fz[i] += f.z;
    p_.tx[i] += t.x; p_.ty[i] += t.y; p_.tz[i] += t.z;
  };

  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto [i, j] = pairs_[k];
    const Vec3 d = p_.position(i) - p_.position(j);
    const double reach = p_.radius[i] + p_.radius[j];
    const double dist2 = norm2(d);
    if (dist2 >= reach * reach) {
      pair_history_[k] = {};  // the contact opened (or never formed): forget its history
      continue;
    }
    const double dist = std::sqrt(dist2);
    const Vec3 nrm = d / dist;
    const double overlap = reach - dist;
    const double ai = p_.radius[i] - 0.5 * overlap, aj = p_.radius[j] - 0.5 * overlap;
    const Vec3 vel = (p_.velocity(i) + cross(p_.spin(i), -ai * nrm)) -
                     (p_.velocity(j) + cross(p_.spin(j), aj * nrm));
    double m_eff = 1.0 / (p_.inv_mass[i] + p_.inv_mass[j]);
    if (mass_fault) m_eff = p_.fixed(i) ? p_.mass[j] : p_.mass[i];
    const auto out = law_.evaluate({nrm, overlap, vel, m_eff, s_.friction}, pair_history_[k], s_.dt);
    pair_history_[k] = out.history;
    const Vec3 arm_t = cross(nrm, out.tangential_force);
    add_force(i, out.force, -ai * arm_t);
    add_force(j, -out.force, -aj * arm_t);
    const double kn = law_.normal_stiffness(m_eff);
    elastic += 0.5 * kn * overlap * overlap + 0.5 * ks_ratio * kn * norm2(out.history);
    max_ratio = std::max(max_ratio, overlap / reach);
    ++contacts;
    if (observer_)
      observer_->on_contact({false, i, j, nrm, overlap, vel, m_eff, out.normal_force, out.force,
                             out.tangential_force});
  }

  const bool wall_fault = law_.parameters().faults.wall_velocity_ignored;
  for (auto& c : wall_candidates_) {
    const auto t = touch(walls_[c.wall], p_.position(c.i), p_.radius[c.i]);
    if (!t) {
      c.history = {};
      continue;
    }
    const std::uint32_t i = c.i;
    const double ai = p_.radius[i] - 0.5 * t->overlap;
    const Vec3 wall_v = wall_fault ? Vec3{} : t->wall_velocity;
    const Vec3 vel = p_.velocity(i) + cross(p_.spin(i), -ai * t->normal) - wall_v;
    const double m_eff = p_.mass[i];
    const auto out = law_.evaluate({t->normal, t->overlap, vel, m_eff, t->friction}, c.history, s_.dt);
    c.history = out.history;
    add_force(i, out.force, -ai * cross(t->normal, out.tangential_force));
    const double kn = law_.normal_stiffness(m_eff);
    elastic += 0.5 * kn * t->overlap * t->overlap + 0.5 * ks_ratio * kn * norm2(out.history);
    max_ratio = std::max(max_ratio, t->overlap / (2.0 * p_.radius[i]));
    ++contacts;
    if (observer_)
      observer_->on_contact({true, i, c.wall, t->normal, t->overlap, vel, m_eff, out.normal_force,
                             out.force, out.tangential_force});
  }
  elastic_ = elastic;
  max_overlap_ = max_ratio;
  contacts_ = contacts;
}

void Simulation::kick(double h) {
  const Vec3 g = s_.gravity;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double im = p_.inv_mass[i];
    if (im == 0.0) continue;  // fixed particles keep their prescribed velocity
    p_.vx[i] += h * (p_.fx[i] * im + g.x);
    p_.vy[i] += h * (p_.fy[i] * im + g.y);
    p_.vz[i] += h * (p_.fz[i] * im + g.z);
    const double ii = p_.inv_inertia[i];
    p_.wx[i] += h * p_.tx[i] * ii;
    p_.wy[i] += h * p_.ty[i] * ii;
    p_.wz[i] += h * p_.tz[i] * ii;
  }
}

void Simulation::step() {
  const double dt = s_.dt;
  kick(0.5 * dt);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.x[i] += dt * p_.vx[i];
    p_.y[i] += dt * p_.vy[i];
    p_.z[i] += dt * p_.vz[i];
  }
  if (needs_rebuild()) rebuild();
  compute_forces();
  kick(0.5 * dt);
  time_ += dt;
  ++steps_;
}

double Simulation::potential_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!p_.fixed(i)) e -= p_.mass[i] * dot(s_.gravity, p_.position(i));
  return e;
}

}  // namespace dem
