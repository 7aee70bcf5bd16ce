// Binary head-on collisions: restitution and contact duration against the analytic solution of
// the damped linear oscillator, δ'' + 2γ_n δ' + ω0² δ = 0 (exact e and Δt_c without the clamp;
// Schwager & Pöschel 2007 with it), over e, size ratio and onset phase.
//
// Error model (h = Δt/Δt_c), measured in docs/verification.md:
//  - the dashpot jumps to 2γ_n m v at onset; a contact starting a fraction φ into a step misses
//    up to one step of it, so the worst |Δe| is first order, ≤ 2|ln e| h;
//  - forces see half-step velocities, so the dashpot lags by Δt/2; this shortens the contact by
//    ½|ln e| h relative to Δt_c on average; the elastic part alone is O(h²) in Δt_c and O(h³) in e.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "verify/collision.hpp"
#include "verify/contact_cases.hpp"

namespace verify {

namespace {

struct PhaseStats {
  double e_worst = 0, e_mean = 0, tc_worst = 0, tc_mean = 0;  // e absolute, tc relative
};

PhaseStats over_phases(CollisionSetup s, int phases, double e_ref, double tc_ref) {
  PhaseStats st;
  for (int k = 0; k < phases; ++k) {
    s.onset_phase = (k + 0.5) / phases;
    const auto r = collide(s);
    const double de = r.restitution - e_ref;
    const double t = s.contact.clamp_attraction ? r.force_time : r.contact_time;
    const double dtc = (t - tc_ref) / tc_ref;
    st.e_worst = std::max(st.e_worst, std::fabs(de));
    st.tc_worst = std::max(st.tc_worst, std::fabs(dtc));
    st.e_mean += de / phases;
    st.tc_mean += dtc / phases;
  }
  return st;
}

std::string label(double e, double d1, double d2) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "e=%.2f d=%.2f+%.2f mm", e, d1 * 1e3, d2 * 1e3);
  return buf;
}

}  // namespace

void binary_collision_cases(Report& r, const ContactOptions& o) {
  const std::string g = "binary head-on collision (tc/dt=50, h=dt/tc)";
  const double h = 1.0 / 50.0;
  // Size pairs: equal, ratios 2, 3, 4 (mass ratio 64), and the ±5 % polydispersity extremes.
  const double pairs[][2] = {{2e-3, 2e-3}, {2e-3, 4e-3}, {2e-3, 6e-3}, {1e-3, 4e-3},
                             {1.9e-3, 2.1e-3}, {1.9e-3, 4.2e-3}, {2.1e-3, 3.8e-3}};
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.87, 1.0}) {
    const double le = std::fabs(std::log(e));
    PhaseStats worst;  // over all size pairs: the largest of each statistic
    std::string at_e, at_mean, at_tc;
    for (const auto& d : pairs) {
      CollisionSetup s;
      s.d1 = d[0];
      s.d2 = d[1];
      s.contact.restitution = e;
      s.faults = o.faults;
      s.dt_ratio = 50.0;
      const auto st = over_phases(s, o.phases, e, s.contact.collision_time);
      const std::string at = label(e, d[0], d[1]);
      if (st.e_worst >= worst.e_worst) { worst.e_worst = st.e_worst; at_e = at; }
      if (std::fabs(st.e_mean) >= std::fabs(worst.e_mean)) { worst.e_mean = st.e_mean; at_mean = at; }
      if (std::fabs(st.tc_mean) >= std::fabs(worst.tc_mean)) { worst.tc_mean = st.tc_mean; at_tc = at; }
    }
    r.add(g, "e, worst phase, worst of 7 pairs: " + at_e, e + worst.e_worst, e,
          2.0 * le * h + 4.0 * h * h * h, "exact e of the linear law; tol 2|ln e|h + 4h^3");
    r.add(g, "e, mean over phases, worst pair: " + at_mean, e + worst.e_mean, e,
          0.5 * le * h + h * h * h, "exact e; tol |ln e|h/2 + h^3");
    r.add(g, "tc, mean over phases, worst pair: " + at_tc, 1e-4 * (1 + worst.tc_mean), 1e-4,
          0.75 * le * h + h * h, "pi/sqrt(w0^2-g^2) = tc; tol (3/4)|ln e|h + h^2", true);
  }
  r.note("binary: 7 size pairs (ratios 1-4, mass ratio to 64, 0.95-1.05 d extremes) x " +
         std::to_string(o.phases) + " onset phases per e");

  // The clamped law: the contact ends where the force vanishes, e rises (0.8734 for e = 0.87).
  for (double e : {0.3, 0.87}) {
    CollisionSetup s;
    s.contact.restitution = e;
    s.contact.clamp_attraction = true;
    s.faults = o.faults;
    const auto ref = clamped_reference(e, s.contact.collision_time);
    const auto st = over_phases(s, o.phases, ref.restitution, ref.duration);
    const double le = std::fabs(std::log(e));
    char q[96];
    std::snprintf(q, sizeof q, "clamped F_n>=0: e mean, e=%.2f", e);
    r.add("binary, clamped normal force", q, ref.restitution + st.e_mean, ref.restitution,
          0.5 * le * h + h * h * h, "Schwager & Poeschel 2007, e^{-g t*}(cos wt* - g/w sin wt*)");
    std::snprintf(q, sizeof q, "clamped F_n>=0: force duration mean, e=%.2f", e);
    r.add("binary, clamped normal force", q, ref.duration * (1 + st.tc_mean), ref.duration,
          0.75 * le * h + h * h, "t* = (pi - atan2(2gw, w^2-g^2))/w", true);
  }
}

}  // namespace verify
