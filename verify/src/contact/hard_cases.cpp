// Hard cases: impacts deep enough for 10 % overlap, a mass ratio of 4096, a 4 mm sphere resting
// on a bed of fixed 0.25 mm wall particles, a dense packing settling under gravity, and a time
// step beyond the stable bound.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "dem/engine/simulation.hpp"
#include "verify/collision.hpp"
#include "verify/contact_cases.hpp"

namespace verify {

namespace {

// Sums what the walls (or fixed particles) push on the free particles.
struct SupportForce : dem::ContactObserver {
  const dem::Particles* p = nullptr;
  double fz = 0.0, overlap_nz = 0.0;  // Σ F_z from supports, Σ δ n_z over support contacts
  void on_contact(const dem::ContactSample& s) override {
    const bool support = s.wall || p->fixed(s.j) || p->fixed(s.i);
    if (!support) return;
    const double sign = (!s.wall && p->fixed(s.i)) ? -1.0 : 1.0;  // force on the free one
    fz += sign * s.force.z;
    overlap_nz += s.overlap * std::fabs(s.normal.z);
  }
};

}  // namespace

void hard_cases(Report& r, const ContactOptions& o) {
  const double h = 1.0 / 50.0;
  const std::string g = "hard cases";
  // 10 % overlap: the linear law is scale-free, so e and Δt_c do not change with speed.
  {
    CollisionSetup s;
    s.faults = o.faults;
    const double w0 = std::sqrt(dem::ContactLaw(s.contact, s.faults).omega0_squared());
    s.speed = 0.1 * 0.5 * (s.d1 + s.d2) * w0 * 1.07;  // peak δ ≈ 0.93 v/ω0 at e = 0.87
    const auto c = collide(s);
    const double le = std::fabs(std::log(0.87));
    r.add(g, "peak overlap / (r1 + r2) at v = " + std::to_string(s.speed) + " m/s",
          c.max_overlap / (0.5 * (s.d1 + s.d2)), 0.10, 0.02, "target of the case");
    r.add(g, "e at 10 % overlap", c.restitution, 0.87, 2 * le * h + 4 * h * h * h, "exact e");
    r.add(g, "tc at 10 % overlap", c.contact_time, 1e-4, 0.75 * le * h + h * h, "exact tc", true);
  }
  // Mass ratio 4096: 0.25 mm against 4 mm, both free.
  {
    CollisionSetup s;
    s.d1 = 0.25e-3;
    s.d2 = 4e-3;
    s.speed = 0.5;
    s.faults = o.faults;
    const auto c = collide(s);
    const double le = std::fabs(std::log(0.87));
    r.add(g, "e, 0.25 mm on 4 mm (mass ratio 4096)", c.restitution, 0.87, 2 * le * h + 4 * h * h * h,
          "exact e, m_eff");
    r.add(g, "tc, 0.25 mm on 4 mm (mass ratio 4096)", c.contact_time, 1e-4,
          0.75 * le * h + h * h, "exact tc", true);
  }
  // A 4 mm sphere settling on a hexagonal bed of fixed 0.25 mm particles (frictionless, so the
  // normal forces alone carry it): at rest Σ k_n δ_k n_z,k = m g with k_n = m ω0² for every
  // support, so Σ δ_k n_z,k = g / ω0². Averaged over the last 1000 steps.
  {
    dem::ContactParameters cp;
    cp.restitution = 0.3;
    dem::SimulationSettings s;
    s.dt = cp.collision_time / 50.0;
    s.skin = 5e-5;
    s.friction = 0.0;
    s.friction_fixed = 0.0;
    dem::Particles p;
    const double rw = 0.125e-3;
    for (int a = -14; a <= 14; ++a)
      for (int b = -14; b <= 14; ++b)
        p.add_fixed({(a + 0.5 * (b & 1)) * 2 * rw, b * std::sqrt(3.0) * rw, 0.0}, rw);
    // Dropped above the centroid of three bed particles: it comes to rest in that pocket.
    const auto big = p.add({rw, rw / std::sqrt(3.0), rw + 2e-3 + 1e-4}, 2e-3, 1308.0);
    dem::Simulation sim(std::move(p), dem::ContactLaw(cp, o.faults), s);
    sim.run(static_cast<long>(0.05 / s.dt));
    SupportForce obs;
    obs.p = &sim.particles();
    sim.set_observer(&obs);
    const int avg = 1000;
    sim.run(avg);
    const double m = sim.particles().mass[big];
    r.add(g, "4 mm on fixed 0.25 mm bed (mu=0): sum delta n_z", obs.overlap_nz / avg,
          9.81 / sim.law().omega0_squared(), 1e-3, "static equilibrium, k_n = m w0^2", true);
    r.add(g, "4 mm on fixed 0.25 mm bed: support force / weight", obs.fz / avg / (m * 9.81), 1.0,
          1e-3, "static equilibrium", true);
    r.add_property(g, "4 mm sphere stays above the 0.25 mm bed", sim.particles().z[big] > 2e-3,
                   "no passage through the wall layer");
  }
  // Dense packing: 400 mixed 2 + 4 mm spheres in a box settle; the floor carries the weight.
  {
    // A broken law can blow the packing apart (the neighbour search then refuses non-finite
    // positions): that is a failed row, and the suite goes on to its end.
    std::string error;
    try {
      dem::ContactParameters cp;
      cp.collision_time = 5e-4;  // the softer CI-tier collision time
      cp.restitution = 0.3;
      dem::SimulationSettings s;
      s.dt = cp.collision_time / 20.0;
      s.friction = 0.5;
      s.skin = 4e-4;
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      dem::Particles p;
      const double L = 0.02;
      for (int k = 0; k < 400; ++k) {  // a loose lattice, then gravity packs it
        const int ix = k % 5, iy = (k / 5) % 5, iz = k / 25;
        const double rad = (k % 4 == 0 ? 2e-3 : 1e-3) * (0.95 + 0.1 * u(rng));
        p.add({(ix + 0.5) * 4e-3, (iy + 0.5) * 4e-3, 2.5e-3 + iz * 4.2e-3}, rad, 1308.0);
      }
      dem::Simulation sim(std::move(p), dem::ContactLaw(cp, o.faults), s);
      sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {}, 0.5});
      sim.add_wall(dem::FlatWall{{0, 0, 0}, {1, 0, 0}, {}, 0.5});
      sim.add_wall(dem::FlatWall{{L, 0, 0}, {-1, 0, 0}, {}, 0.5});
      sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 1, 0}, {}, 0.5});
      sim.add_wall(dem::FlatWall{{0, L, 0}, {0, -1, 0}, {}, 0.5});
      // With dissipation only, E = K + U + elastic can never rise (to the integrator's error).
      double max_overlap = 0.0, max_rise = 0.0, e_prev = sim.mechanical_energy();
      const double e0 = e_prev;
      for (long k = 0; k < static_cast<long>(1.0 / s.dt); ++k) {
        sim.step();
        max_overlap = std::max(max_overlap, sim.max_overlap());
        const double e_now = sim.mechanical_energy();
        max_rise = std::max(max_rise, (e_now - e_prev) / std::fabs(e0));
        e_prev = e_now;
      }
      double weight = 0.0;
      for (std::size_t i = 0; i < sim.particles().size(); ++i) weight += sim.particles().mass[i] * 9.81;
      // Floor force: total vertical wall force minus what the side walls carry by friction.
      struct Floor : dem::ContactObserver {
        double fz = 0.0;
        void on_contact(const dem::ContactSample& c) override {
          if (c.wall) fz += c.force.z;
        }
      } floor;
      sim.set_observer(&floor);
      sim.step();
      const double ke = sim.kinetic_energy();
      char q[128];
      std::snprintf(q, sizeof q, "dense packing (400, 1 s): walls carry the weight (KE = %.1e J)", ke);
      r.add(g, q, floor.fz / weight, 1.0, 1e-3, "static equilibrium of the whole packing", true);
      // Overlap bound: an undamped binary impact at the free-fall speed from the top layer,
      // δ ≤ v/ω0 with v = √(2 g H), relative to the smallest contact r_i + r_j ≈ 1.9 mm.
      const double H = 2.5e-3 + 15 * 4.2e-3;
      const double bound = std::sqrt(2 * 9.81 * H) / std::sqrt(sim.law().omega0_squared()) / 1.9e-3;
      r.add(g, "dense packing: largest overlap / (r_i + r_j) during settling", max_overlap, 0.0, bound,
            "free-fall impact bound sqrt(2gH)/w0 (tc = 5e-4 s)");
      r.add(g, "dense packing: largest rise of E over one step / |E0|", max_rise, 0.0, 1e-6,
            "dissipation only: E never increases; tol 1e-6");
  
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    r.add_property(g, "dense packing (400, 1 s): the run ends without an error" + (error.empty() ? "" : ": " + error),
                   error.empty(), "a stable contact law keeps every position finite");
  }
  // A time step beyond the stable bound is refused before the run, naming the bound.
  {
    dem::ContactParameters cp;
    dem::SimulationSettings s;
    s.dt = cp.collision_time;  // tc/dt = 1
    bool refused = false;
    std::string msg;
    try {
      dem::Particles p;
      p.add({0, 0, 0}, 1e-3, 1308.0);
      dem::Simulation sim(std::move(p), dem::ContactLaw(cp, o.faults), s);
    } catch (const std::invalid_argument& e) {
      msg = e.what();
      refused = msg.find("stable bound") != std::string::npos;
    }
    r.add_property(g, "dt = tc refused before the run: " + msg.substr(0, 60) + "...", refused,
                   "Verlet bound 2(sqrt(1+z^2)-z)/w");
  }
}

}  // namespace verify
