#include "verify/collision.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dem/engine/simulation.hpp"

namespace verify {

using dem::Vec3;

namespace {

// Records the single contact of particle 0 step by step.
struct Recorder : dem::ContactObserver {
  const dem::ContactLaw* law = nullptr;
  double dt = 0.0, mu = 0.0;
  bool seen = false;  // a contact was evaluated in the current step
  dem::ContactSample last;
  double raw_fn = 0.0;  // unclamped F_n of the last sample
  CollisionResult* r = nullptr;

  void on_contact(const dem::ContactSample& s) override {
    if (s.i != 0 && !(s.j == 0 && !s.wall)) return;
    seen = true;
    last = s;
    const double vn = dot(s.velocity, s.normal);
    raw_fn = s.m_eff * (law->omega0_squared() * s.overlap - 2.0 * law->gamma() * vn);
    r->normal_impulse += s.normal_force * dt;
    r->normal_impulse_plus += std::max(s.normal_force, 0.0) * dt;
    r->dashpot_work += -2.0 * law->gamma() * s.m_eff * vn * vn * dt;
    r->tangential_work += dot(s.tangential_force, s.velocity - vn * s.normal) * dt;
    r->max_overlap = std::max(r->max_overlap, s.overlap);
    const double ft = norm(s.tangential_force);
    if (ft > 0.0)
      r->max_history_off_plane =
          std::max(r->max_history_off_plane, std::fabs(dot(s.tangential_force, s.normal)) / ft);
    const double cap = mu * std::max(s.normal_force, 0.0);
    r->max_coulomb_excess = std::max(r->max_coulomb_excess, ft - cap);
    if (ft >= cap * (1.0 - 1e-12) && (ft > 0.0 || norm(s.velocity - vn * s.normal) > 0.0))
      ++r->sliding_steps;
  }
};

double mass_of(double d, double rho) { return rho * std::numbers::pi / 6.0 * d * d * d; }

}  // namespace

CollisionResult collide(const CollisionSetup& c) {
  if (!(c.onset_phase >= 0.0 && c.onset_phase < 1.0))
    throw std::invalid_argument("onset_phase must be in [0, 1)");
  if (!(c.speed > 0.0)) throw std::invalid_argument("speed must be > 0");
  if (!(c.angle_deg >= 0.0 && c.angle_deg < 90.0))
    throw std::invalid_argument("angle_deg must be in [0, 90)");
  const double dt = c.contact.collision_time / c.dt_ratio;
  const double psi = c.angle_deg * std::numbers::pi / 180.0;
  const double r1 = 0.5 * c.d1, r2 = 0.5 * c.d2;
  const double m1 = mass_of(c.d1, c.density);
  const bool pair = c.target == Target::particle;
  const double m2 = pair ? mass_of(c.d2, c.density) : INFINITY;
  const double m_eff = pair ? m1 * m2 / (m1 + m2) : m1;

  // Relative velocity of 1 with respect to the target, in the y–z plane; at the onset time t_s
  // the bodies just touch with normal +z.
  const Vec3 V{0.0, c.speed * std::sin(psi), -c.speed * std::cos(psi)};
  const double t_s = (2.0 + c.onset_phase) * dt;
  dem::Particles p;
  Vec3 touch_pos;  // centre of particle 1 at t_s
  if (pair) touch_pos = {0.0, 0.0, r1 + r2};
  else if (c.target == Target::flat_wall) touch_pos = {0.0, 0.0, r1};
  else touch_pos = {0.0, 0.0, -c.sphere_radius + r1};
  Vec3 v1 = V, v2{};
  if (pair) {
    v1 = V * (m2 / (m1 + m2));
    v2 = -V * (m1 / (m1 + m2));
  }
  p.add(touch_pos - v1 * t_s, r1, c.density, 1);
  if (pair) {
    p.add(-v2 * t_s, r2, c.density, 2);
    p.set_velocity(1, v2);
  }
  p.set_velocity(0, v1);
  p.set_spin(0, {c.spin, 0.0, 0.0});

  dem::SimulationSettings set;
  set.dt = dt;
  set.gravity = {};
  set.friction = c.mu;
  set.skin = 0.1 * std::min(r1, pair ? r2 : r1);
  dem::Simulation sim(std::move(p), dem::ContactLaw(c.contact, c.faults), set);
  if (c.target == Target::flat_wall)
    sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {0, c.wall_speed, 0}, c.mu});
  else if (c.target == Target::sphere_wall)
    sim.add_wall(dem::SphereWall{{0, 0, 0}, c.sphere_radius, c.wall_speed / c.sphere_radius, c.mu});

  CollisionResult r;
  r.m1 = m1;
  r.m_eff = m_eff;
  r.r1 = r1;
  Recorder rec;
  rec.law = &sim.law();
  rec.dt = dt;
  rec.mu = c.mu;
  rec.r = &r;
  sim.set_observer(&rec);
  const auto& P = sim.particles();
  r.kinetic_before = P.kinetic_energy();
  r.normal_kinetic_before = 0.5 * m_eff * V.z * V.z;

  // Contact-point tangential velocity of 1 relative to the target along the in-plane tangent.
  auto wall_velocity_at_contact = [&](const Vec3& n) {
    if (c.target == Target::flat_wall) return Vec3{0, c.wall_speed, 0};
    if (c.target == Target::sphere_wall) {
      const Vec3 cp = P.position(0) - r1 * n;
      return cross(Vec3{c.wall_speed / c.sphere_radius, 0, 0}, cp);
    }
    return Vec3{};
  };
  auto contact_velocity = [&](const Vec3& n) {
    Vec3 vc = P.velocity(0) + cross(P.spin(0), -r1 * n);
    if (pair) vc -= P.velocity(1) + cross(P.spin(1), r2 * n);
    return vc - wall_velocity_at_contact(n);
  };
  auto tangential = [&](const Vec3& vc, const Vec3& n) {
    Vec3 t = Vec3{0, 1, 0} - n.y * n;
    return dot(vc, t / norm(t));
  };
  r.u_before = tangential(contact_velocity({0, 0, 1}), {0, 0, 1});
  const double v1y_before = P.vy[0], w1x_before = P.wx[0];

  bool started = false, ended = false;
  double prev_overlap = 0.0, prev_fn = 0.0, prev_t = 0.0;
  std::vector<double> tu, uu;  // contact-point tangential velocity against its (half-step) time
  const long max_steps = static_cast<long>(50.0 * c.dt_ratio) + 1000;
  Vec3 n_last{0, 0, 1};
  while (r.steps < max_steps) {
    rec.seen = false;
    sim.step();
    ++r.steps;
    const double t = sim.time();
    if (rec.seen) {
      if (!started) started = true;
      if (r.force_time == 0.0 && rec.raw_fn <= 0.0 && prev_fn > 0.0)
        r.force_time = prev_t + dt * prev_fn / (prev_fn - rec.raw_fn) - t_s;
      prev_overlap = rec.last.overlap;
      prev_fn = rec.raw_fn;
      prev_t = t;
      n_last = rec.last.normal;
      tu.push_back(t - 0.5 * dt);
      uu.push_back(tangential(rec.last.velocity, n_last));
    } else if (started) {
      // Geometric overlap now (≤ 0): interpolate the end of the contact linearly.
      double overlap_now;
      if (pair) overlap_now = r1 + r2 - norm(P.position(0) - P.position(1));
      else if (c.target == Target::flat_wall) overlap_now = r1 - P.z[0];
      else overlap_now = norm(P.position(0)) + r1 - c.sphere_radius;
      r.contact_time = prev_t + dt * prev_overlap / (prev_overlap - overlap_now) - t_s;
      if (r.force_time == 0.0)  // force stayed positive to the end of the overlap
        r.force_time = r.contact_time;
      ended = true;
      break;
    }
  }
  if (!ended) throw std::runtime_error("collision did not end within the step budget");

  const Vec3 n = n_last;
  Vec3 vrel = P.velocity(0) - (pair ? P.velocity(1) : Vec3{});
  r.restitution = dot(vrel, n) / c.speed / std::cos(psi);
  r.kinetic_after = P.kinetic_energy();
  r.spin_after = P.wx[0];
  r.spin_change = P.wx[0] - w1x_before;
  r.tangential_velocity_change = P.vy[0] - v1y_before;
  const double u_after = tangential(contact_velocity(n), n);
  r.tangential_restitution = r.u_before != 0.0 ? -u_after / r.u_before : 0.0;
  // u at half the ideal contact time, interpolated between the bracketing samples.
  const double t_mid = t_s + 0.5 * c.contact.collision_time;
  for (std::size_t k = 1; k < tu.size(); ++k)
    if (tu[k - 1] <= t_mid && t_mid <= tu[k]) {
      const double w = (t_mid - tu[k - 1]) / (tu[k] - tu[k - 1]);
      r.u_mid = (1 - w) * uu[k - 1] + w * uu[k];
    }
  return r;
}

Clamped clamped_reference(double e, double tc) {
  // δ(t) ∝ e^{−γt} sin(ωt), ω = π/tc; the clamped force vanishes where
  // (ω² − γ²) sin ωt + 2γω cos ωt = 0, i.e. ωt* = π − atan2(2γω, ω² − γ²).
  const double w = std::numbers::pi / tc, g = -std::log(e) / tc;
  const double wt = std::numbers::pi - std::atan2(2.0 * g * w, w * w - g * g);
  const double ts = wt / w;
  const double rate = std::exp(-g * ts) * (w * std::cos(wt) - g * std::sin(wt)) / w;
  return {-rate, ts};
}

}  // namespace verify

namespace verify {
double sliding_impulse_tolerance(const dem::ContactParameters& c, double mu, double tan_psi,
                                 double dt) {
  const dem::ContactLaw law(c);
  const double g = std::fabs(law.gamma());
  const double excess = c.stiffness_ratio * tan_psi - mu;
  if (!(excess > 0.0)) return INFINITY;  // not gross sliding from the start
  const double ts = 2.0 * g * mu / (law.omega0_squared() * excess);
  return 2.0 * g * (ts + dt) / (1.0 + c.restitution) + 1e-9;
}
}  // namespace verify
