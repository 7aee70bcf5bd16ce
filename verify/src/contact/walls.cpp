// Impacts on the analytic walls: normal restitution and duration on the flat and the spherical
// wall (m_eff = m_i), and the wall's surface velocity ω × r seen by the contact law.
#include <algorithm>
#include <cmath>
#include <string>

#include "verify/collision.hpp"
#include "verify/contact_cases.hpp"

namespace verify {

void wall_impact_cases(Report& r, const ContactOptions& o) {
  const double h = 1.0 / 50.0, e = 0.87, le = std::fabs(std::log(e));
  for (Target t : {Target::flat_wall, Target::sphere_wall}) {
    const std::string g = t == Target::flat_wall ? "normal impact, flat wall"
                                                 : "normal impact, spherical wall R=3.5 cm";
    for (double d : {2e-3, 4e-3}) {
      double e_worst = 0, e_mean = 0, tc_mean = 0;
      for (int k = 0; k < o.phases; ++k) {
        CollisionSetup s;
        s.target = t;
        s.d1 = d;
        s.faults = o.faults;
        s.onset_phase = (k + 0.5) / o.phases;
        const auto c = collide(s);
        e_worst = std::max(e_worst, std::fabs(c.restitution - e));
        e_mean += (c.restitution - e) / o.phases;
        tc_mean += (c.contact_time / s.contact.collision_time - 1.0) / o.phases;
      }
      const std::string at = " d=" + std::to_string(static_cast<int>(d * 1e3)) + " mm";
      r.add(g, "e worst over phases" + at, e + e_worst, e, 2 * le * h + 4 * h * h * h,
            "exact e, m_eff = m_i; tol 2|ln e|h + 4h^3");
      r.add(g, "e mean over phases" + at, e + e_mean, e, 0.5 * le * h + h * h * h,
            "exact e; tol |ln e|h/2 + h^3");
      r.add(g, "tc mean over phases" + at, 1e-4 * (1 + tc_mean), 1e-4, 0.75 * le * h + h * h,
            "exact tc; tol (3/4)|ln e|h + h^2", true);
    }
  }

  // A rotating sphere drags a particle that lands on it: its surface at the contact moves at
  // ω R along +y, so the particle gains μ ∫F_n⁺ dt / m along +y (gross sliding: U/v = 5).
  {
    CollisionSetup s;
    s.target = Target::sphere_wall;
    s.speed = 0.2;
    s.wall_speed = 1.0;
    s.mu = 0.3;
    s.faults = o.faults;
    const auto c = collide(s);
    const double ref = s.mu * c.normal_impulse_plus / c.m1;
    r.add("rotating spherical wall drags the particle", "dv_y = mu int F_n+ dt / m (U = wR = 1 m/s)",
          c.tangential_velocity_change, ref,
          sliding_impulse_tolerance(s.contact, s.mu, s.wall_speed / s.speed, 1e-4 / s.dt_ratio),
          "Coulomb sliding against the wall velocity w x r; tol: initial stick", true);
  }
  // Galilean invariance of a moving flat wall: the same impact seen from the wall's frame.
  {
    CollisionSetup moving;
    moving.target = Target::flat_wall;
    moving.speed = 1.0;
    moving.angle_deg = 60.0;
    moving.wall_speed = 0.5;
    moving.mu = 0.3;
    moving.faults = o.faults;
    CollisionSetup fixed = moving;
    const double vy = std::sin(moving.angle_deg * M_PI / 180.0) - moving.wall_speed;
    const double vz = std::cos(moving.angle_deg * M_PI / 180.0);
    fixed.wall_speed = 0.0;
    fixed.speed = std::hypot(vy, vz);
    fixed.angle_deg = std::atan2(vy, vz) * 180.0 / M_PI;
    const auto a = collide(moving), b = collide(fixed);
    r.add("moving flat wall (frame invariance)", "dv_y, wall at 0.5 m/s vs fixed wall in its frame",
          a.tangential_velocity_change, b.tangential_velocity_change, 1e-9,
          "the same impact computed in the wall frame", true);
    r.add("moving flat wall (frame invariance)", "spin after, moving vs fixed wall", a.spin_after,
          b.spin_after, 1e-9, "the same impact computed in the wall frame", true);
  }
}

}  // namespace verify
