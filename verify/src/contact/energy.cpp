// Energy: the loss of a frictionless collision against (1 − e²) of the normal relative kinetic
// energy, the sign of the dashpot and friction work over every contact, and the energy error of
// an elastic frictionless gas in a closed sphere over 10⁵ steps at three time steps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "dem/engine/simulation.hpp"
#include "verify/collision.hpp"
#include "verify/contact_cases.hpp"

namespace verify {

GasResult elastic_gas(int n, double dt_ratio, long steps, const dem::Faults& faults) {
  const double R = 0.015, rad = 1e-3;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dem::Particles p;
  while (static_cast<int>(p.size()) < n) {
    const dem::Vec3 c{u(rng) * R, u(rng) * R, u(rng) * R};
    if (norm(c) > R - 1.05 * rad) continue;
    bool free = true;
    for (std::size_t k = 0; k < p.size() && free; ++k)
      free = norm(c - p.position(k)) > 2.05 * rad;
    if (!free) continue;
    const auto i = p.add(c, rad, 1308.0);
    p.set_velocity(i, {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)});
  }
  dem::ContactParameters cp;
  cp.restitution = 1.0;
  dem::SimulationSettings s;
  s.dt = cp.collision_time / dt_ratio;
  s.gravity = {};
  s.friction = 0.0;
  s.skin = 0.2 * rad;
  dem::Simulation sim(std::move(p), dem::ContactLaw(cp, faults), s);
  sim.add_wall(dem::SphereWall{{0, 0, 0}, R, 0.0, 0.0});
  const double e0 = sim.mechanical_energy();
  GasResult g{dt_ratio, 0.0, 0.0, 0};
  for (long k = 0; k < steps; ++k) {
    sim.step();
    g.max_error = std::max(g.max_error, std::fabs(sim.mechanical_energy() - e0) / e0);
  }
  g.final_error = (sim.mechanical_energy() - e0) / e0;
  g.rebuilds = static_cast<long>(sim.rebuilds());
  return g;
}

void energy_cases(Report& r, const ContactOptions& o) {
  // Frictionless binary collisions: ΔK = (1 − e_measured²) ½ m_eff V_n².
  {
    // Head-on pairs and an oblique flat-wall impact: the normal does not turn during contact.
    double worst = 0.0;
    for (double e : {0.3, 0.87})
      for (Target t : {Target::particle, Target::flat_wall}) {
      CollisionSetup s;
      s.target = t;
      s.d2 = 4e-3;
      s.mu = 0.0;
      s.angle_deg = t == Target::flat_wall ? 30.0 : 0.0;
      s.contact.restitution = e;
      s.faults = o.faults;
      const auto c = collide(s);
      const double lost = c.kinetic_before - c.kinetic_after;
      const double ref = (1.0 - c.restitution * c.restitution) * c.normal_kinetic_before;
      worst = std::max(worst, std::fabs(lost - ref) / ref);
    }
    r.add("energy", "frictionless: |dK - (1-e^2) K_n| / ((1-e^2) K_n), pair + wall, e=.3, .87",
          worst, 0.0, 1e-9, "momentum conservation + definition of e");
  }
  // Dashpot and friction never do positive work over a contact.
  {
    double dash = -INFINITY, fric = -INFINITY;
    for (double e : {0.3, 0.87})
      for (double mu : {0.1, 0.7, 2.0})
        for (double psi : {0.0, 20.0, 45.0, 70.0, 85.0})
          for (Target t : {Target::particle, Target::flat_wall}) {
            CollisionSetup s;
            s.target = t;
            s.d2 = 4e-3;
            s.mu = mu;
            s.angle_deg = psi;
            s.spin = 200.0;
            s.contact.restitution = e;
            s.faults = o.faults;
            const auto c = collide(s);
            dash = std::max(dash, c.dashpot_work / c.kinetic_before);
            fric = std::max(fric, c.tangential_work / c.kinetic_before);
          }
    r.add_property("energy", "dashpot work <= 0 over every contact (60 impacts)", dash <= 0.0,
                   "W = -int 2 g m_eff v_n^2 dt");
    r.add_property("energy", "tangential (spring + slip) work <= 0 over every contact", fric <= 0.0,
                   "dissipative slip; spring energy released <= stored");
    char buf[128];
    std::snprintf(buf, sizeof buf, "energy: max dashpot work / K0 = %.3e, max tangential work / K0 = %.3e",
                  dash, fric);
    r.note(buf);
  }
  // Elastic gas: e = 1, μ = 0, 300 particles, 10⁵ steps at three Δt.
  {
    std::vector<GasResult> runs;
    for (double ratio : {20.0, 40.0, 80.0}) runs.push_back(elastic_gas(300, ratio, 100000, o.faults));
    const double order = std::log(runs[0].max_error / runs[2].max_error) / std::log(4.0);
    for (const auto& g : runs) {
      char q[128];
      std::snprintf(q, sizeof q, "gas e=1 mu=0, max |dE|/E over 1e5 steps, tc/dt=%.0f", g.dt_ratio);
      const double h = 1.0 / g.dt_ratio;
      r.add("energy, elastic gas (300 particles in a sphere)", q, g.max_error, 0.0, 2.0 * h * h,
            "energy conservation; tol 2h^2 (velocity Verlet, second order)");
    }
    r.add("energy, elastic gas (300 particles in a sphere)",
          "measured order of the energy error (tc/dt 20 -> 80)", order, 2.0, 0.5,
          "velocity Verlet is second order");
  }
}

}  // namespace verify
