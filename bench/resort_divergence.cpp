// How fast a run with periodic re-sorting leaves the same run without (the order of the force
// sums changes, so the trajectories part chaotically), against how far two seeds' observables
// lie apart (docs/performance.md, "How the fast path works, and why"). The CI-tier scene:
// R = 2.5 cm, 30 % fill, 15 rpm, Δt_c = 5e-4 s, Δt = Δt_c/20, smooth wall.
//   resort_divergence [STEPS=10000] [EVERY=2000] [PRINT=1000]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "dem/analysis/analysis.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/tumbler/scene.hpp"

namespace {
dem::Case ci_case() {
  dem::Case c;
  c.name = "ci";
  c.radius = 0.025;
  c.fill = 0.30;
  c.wall = dem::WallKind::smooth;
  c.contact.collision_time = 5e-4;
  c.dt_ratio = 20.0;
  c.settle_time = 0.5;
  return c;
}

dem::Simulation settled(const dem::Case& c, unsigned seed) {
  auto sim = dem::build_scene(c, dem::fill_loose_bed(c, seed));
  sim.set_resort_every(0);
  dem::settle(sim, c);
  dem::start_rotation(sim, c);
  return sim;
}

dem::Simulation copy_of(const dem::Simulation& s, const dem::Case& c) {
  std::stringstream b;
  s.save(b);
  dem::Simulation t(dem::Particles{}, c.contact, dem::settings_of(c));
  t.load(b);
  return t;
}
}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 10000, every = argc > 2 ? std::atol(argv[2]) : 2000,
             print = argc > 3 ? std::atol(argv[3]) : 1000;
  const dem::Case c = ci_case();
  auto a = settled(c, 5);
  auto b = copy_of(a, c);
  auto other = settled(c, 6);  // another seed: the scale of seed-to-seed differences
  b.set_resort_every(static_cast<std::uint64_t>(every));
  std::printf("# %zu particles, dt %.3g s, re-sort every %ld steps in run B (steps counted from the start of settling)\n",
              a.particles().size(), a.settings().dt, every);
  std::printf("# %8s %10s %12s %12s %12s %12s %9s %9s %9s\n", "step", "t_rot[s]", "max|dr|[m]", "KE_A[J]",
              "KE_B[J]", "KE_seed6[J]", "I_A", "I_B", "I_seed6");
  for (long k = 0; k <= steps; k += print) {
    if (k > 0) {
      a.run(static_cast<std::uint64_t>(print));
      b.run(static_cast<std::uint64_t>(print));
      other.run(static_cast<std::uint64_t>(print));
    }
    const dem::Particles pa = a.particles_by_id(), pb = b.particles_by_id();
    double dr = 0.0;
    for (std::size_t i = 0; i < pa.size(); ++i) dr = std::max(dr, norm(pa.position(i) - pb.position(i)));
    std::printf("  %8ld %10.4f %12.4g %12.6g %12.6g %12.6g %+9.5f %+9.5f %+9.5f\n", k, static_cast<double>(k) * c.dt(), dr,
                a.kinetic_energy(), b.kinetic_energy(), other.kinetic_energy(), dem::segregation_index(pa, c.radius),
                dem::segregation_index(pb, c.radius), dem::segregation_index(other.particles(), c.radius));
  }
  std::printf("# re-sorts in B: %llu\n", static_cast<unsigned long long>(b.resorts()));
  return 0;
}
