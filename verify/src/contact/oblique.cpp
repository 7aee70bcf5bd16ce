// Oblique impacts on a flat wall: gross sliding (Coulomb impulse and the 5/2 spin rule), the
// sticking regime of the tangential spring, the history kept in the tangent plane, and the
// tangential restitution against impact angle for the two tangential laws.
//
// Sticking (derivation in docs/contact-model.md): a solid sphere on a wall has tangential
// effective mass m/(1 + m a²/I) = 2m/7, so the contact-point velocity obeys u'' = −ω_t² u with
// ω_t = √(7 k_s / (2 m)), u(t) = u0 cos(ω_t t), and k_s|ζ| = k_s u0 |sin ω_t t| / ω_t. With e = 1
// the normal force is m ω0 v0 sin(ω0 t) ≥ 0 throughout; for k_s = (2/7) k_n, ω_t = ω0 and
// k_s|ζ| / (μ F_n) = (2/7) tan ψ / μ is constant: the contact sticks throughout iff
// tan ψ ≤ (7/2) μ, and then u_f/u0 = cos(ω_t Δt_c) = −1. For e < 1, F_n⁺ reaches 0 before ζ does
// and every contact ends with a short slip, so no e < 1 case sticks throughout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "verify/collision.hpp"
#include "verify/contact_cases.hpp"

namespace verify {

namespace {
std::string fmtq(const char* f, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

void oblique_impact_cases(Report& r, const ContactOptions& o) {
  const double e = 0.87, h = 1.0 / 50.0;
  // Gross sliding: tan ψ ≥ 1.2 · (7/2) μ (1 + e).
  for (double mu : {0.1, 0.2, 0.3}) {
    for (double factor : {1.2, 2.0}) {
      CollisionSetup s;
      s.target = Target::flat_wall;
      s.mu = mu;
      s.faults = o.faults;
      const double tan_psi = factor * 3.5 * mu * (1 + e);
      s.angle_deg = std::atan(tan_psi) * 180.0 / std::numbers::pi;
      const auto c = collide(s);
      const double ref = -mu * c.normal_impulse_plus / c.m1;
      const std::string g = "oblique wall impact, gross sliding";
      r.add(g, fmtq("dv_t = -mu int F_n+ dt/m, mu=%.1f psi=%.1f deg", mu, s.angle_deg),
            c.tangential_velocity_change, ref,
            sliding_impulse_tolerance(s.contact, mu, tan_psi, s.contact.collision_time * h),
            "Coulomb limit; tol: initial stick 2g(t_s+dt)/(1+e)", true);
      // Torque a × F_t with lever a = r − δ/2: Δω = (5/2) Δv_t / r up to δ_max/(2r).
      r.add(g, fmtq("dw = (5/2) dv_t / r, mu=%.1f psi=%.1f deg", mu, s.angle_deg),
            c.spin_change, 2.5 * c.tangential_velocity_change / c.r1,
            c.max_overlap / (2 * c.r1) + 1e-9, "solid sphere I = 2/5 m r^2; tol delta_max/(2r)",
            true);
    }
  }

  // Sticking throughout: e = 1, k_s = (2/7) k_n, tan ψ ≤ (7/2) μ (see the header).
  for (double psi : {10.0, 30.0, 60.0}) {
    CollisionSetup s;
    s.target = Target::flat_wall;
    s.mu = 1.0;
    s.speed = 0.1;
    s.angle_deg = psi;
    s.contact.restitution = 1.0;
    s.faults = o.faults;
    const auto c = collide(s);
    const double wt = std::sqrt(3.5 * s.contact.stiffness_ratio) * std::numbers::pi /
                      s.contact.collision_time;
    const std::string g = "oblique wall impact, sticking (e=1, mu=1)";
    const double tol_geom = c.max_overlap / c.r1;  // lever arm r − δ/2 shifts ω_t
    r.add(g, fmtq("u_f/u_0 = cos(w_t tc), psi=%.0f deg, v=%.1f m/s", psi, s.speed), -c.tangential_restitution,
          std::cos(wt * s.contact.collision_time), 4 * h * h + tol_geom,
          "tangential spring, w_t = sqrt(7 k_s/(2m)); tol 4h^2 + delta_max/r");
    r.add(g, fmtq("u(tc/2)/u_0 = cos(w_t tc/2), psi=%.0f deg, v=%.1f m/s", psi, s.speed), c.u_mid / c.u_before,
          std::cos(0.5 * wt * s.contact.collision_time), 4 * h * h + tol_geom,
          "tangential spring; tol 4h^2 + delta_max/r");
    // Discretely ζ cannot vanish on the very step where δ does, so the last step may slip.
    r.add(g, fmtq("steps at the Coulomb limit, psi=%.0f deg, v=%.1f m/s", psi, s.speed),
          static_cast<double>(c.sliding_steps), 0.0, 1.0,
          "tan psi <= (7/2) mu: sticks throughout; tol: the final step");
  }

  // A spinning pair: the normal turns during the contact, ζ must follow the tangent plane.
  {
    CollisionSetup s;
    s.d2 = 4e-3;
    s.angle_deg = 40.0;
    s.spin = 300.0;
    s.faults = o.faults;
    const auto c = collide(s);
    r.add("oblique pair impact with spin", "max |F_t . n| / |F_t| over the contact",
          c.max_history_off_plane, 0.0, 1e-12, "history rotated into the tangent plane");
  }

  // Tangential restitution against impact angle, both tangential laws (informational table).
  r.note("\ntangential restitution -u_f/u_0 against impact angle, flat wall, e = 0.87, mu = 0.7,"
         " no initial spin:\n  angle   cundall-strack   literal-sign   spin after [rad/s] (CS, LS)");
  for (double psi = 0; psi <= 85.0; psi += 5.0) {
    CollisionSetup s;
    s.target = Target::flat_wall;
    s.angle_deg = psi;
    s.faults = o.faults;
    const auto cs = collide(s);
    s.contact.tangential = dem::TangentialModel::literal_sign;
    const auto ls = collide(s);
    char line[160];
    std::snprintf(line, sizeof line, "  %5.0f   %14.5f   %12.5f   %10.2f %10.2f", psi,
                  cs.tangential_restitution, ls.tangential_restitution, cs.spin_after,
                  ls.spin_after);
    r.note(line);
  }
}

}  // namespace verify
