// Statics and steady motion under gravity: the resting overlap m g / k_n = g / ω0² on a wall,
// and a sphere on an incline, rolling at (5/7) g sin θ while tan θ < (7/2) μ and sliding at
// g (sin θ − μ cos θ) above it.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "dem/engine/simulation.hpp"
#include "verify/contact_cases.hpp"

namespace verify {

namespace {

// One 2 mm sphere on the wall z = 0 with gravity tilted by θ about x (the incline), released
// at its static overlap; returns the sliding-direction acceleration by a least-squares fit.
struct InclineRun {
  double acceleration, overlap;
};
InclineRun incline(double theta, double mu, const dem::Faults& faults, double seconds) {
  const double g = 9.81, rad = 1e-3;
  dem::ContactParameters cp;
  dem::SimulationSettings s;
  s.dt = cp.collision_time / 50.0;
  s.gravity = {0.0, g * std::sin(theta), -g * std::cos(theta)};
  s.friction = mu;
  s.skin = 2e-4;
  const dem::ContactLaw law(cp, faults);
  dem::Particles p;
  p.add({0, 0, rad - g * std::cos(theta) / law.omega0_squared()}, rad, 1308.0);
  dem::Simulation sim(std::move(p), dem::ContactLaw(cp, faults), s);
  sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {}, mu});
  const long steps = static_cast<long>(seconds / s.dt);
  double st = 0, sv = 0, stt = 0, stv = 0, n = 0;
  for (long k = 0; k < steps; ++k) {
    sim.step();
    if (k < steps / 5) continue;  // let the tangential spring's start-up oscillation pass
    const double t = sim.time(), v = sim.particles().vy[0];
    st += t; sv += v; stt += t * t; stv += t * v; n += 1;
  }
  const double a = (n * stv - st * sv) / (n * stt - st * st);
  return {a, rad - sim.particles().z[0]};
}

}  // namespace

void statics_cases(Report& r, const ContactOptions& o) {
  const double g = 9.81;
  // Resting overlap, with strong damping the particle settles within a few ms.
  for (double e : {0.3, 0.87}) {
    dem::ContactParameters cp;
    cp.restitution = e;
    dem::SimulationSettings s;
    s.dt = cp.collision_time / 50.0;
    s.skin = 2e-4;
    const double rad = 2e-3;
    dem::Particles p;
    p.add({0, 0, rad + 1e-5}, rad, 1308.0);
    dem::Simulation sim(std::move(p), dem::ContactLaw(cp, o.faults), s);
    sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {}, 0.7});
    sim.run(static_cast<long>(0.05 / s.dt));
    const double overlap = rad - sim.particles().z[0];
    const double ref = g / sim.law().omega0_squared();  // m g / k_n with k_n = m ω0²
    char q[96];
    std::snprintf(q, sizeof q, "resting overlap on a flat wall, d=4 mm, e=%.2f", e);
    r.add("statics", q, overlap, ref, 1e-6, "m g / k_n", true);
  }
  // Incline.
  const double mu = 0.3;
  for (double deg : {20.0, 40.0, 60.0}) {
    const double th = deg * std::numbers::pi / 180.0;
    const bool rolls = std::tan(th) < 3.5 * mu;
    const auto run = incline(th, mu, o.faults, 0.05);
    const double ref = rolls ? 5.0 / 7.0 * g * std::sin(th) : g * (std::sin(th) - mu * std::cos(th));
    char q[96];
    std::snprintf(q, sizeof q, "incline %.0f deg, mu=0.3: %s", deg, rolls ? "rolls" : "slides");
    r.add("statics, sphere on an incline", q, run.acceleration, ref, 1e-3,
          rolls ? "(5/7) g sin(theta), tan(theta) < (7/2) mu" : "g (sin(theta) - mu cos(theta))",
          true);
  }
}

}  // namespace verify
