// A small scene (free spheres in a sphere wall, a rotating patch of fixed particles) built only
// from API that predates the re-sort: tests/dem/data/checkpoint_v1.bin was saved from it by the
// pre-resort code (commit 0483c58), see make_legacy_checkpoint.cpp.
#pragma once

#include "dem/engine/simulation.hpp"

namespace legacy {

inline dem::Simulation scene() {
  dem::Particles p;
  int k = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c, ++k) {
        const auto i = p.add({2.3e-3 * (a - 1), 2.3e-3 * (b - 1), 2.3e-3 * (c - 1)}, (0.9 + 0.01 * k) * 1e-3,
                             1308.0, k % 2);
        p.set_velocity(i, {0.05 * (k % 3 - 1), 0.03 * (k % 5 - 2), -0.1});
      }
  for (int m = 0; m < 7; ++m) p.add_fixed({1.9e-3 * (m - 3), 0.0, -6.2e-3}, 1e-3, {}, -1);
  dem::ContactParameters cp;
  dem::SimulationSettings s;
  s.dt = cp.collision_time / 40.0;
  s.skin = 2e-4;
  dem::Simulation sim(std::move(p), cp, s);
  sim.add_wall(dem::SphereWall{{0, 0, 0}, 7e-3, 3.0, 0.6});
  sim.set_fixed_rotation(3.0);
  sim.set_energy_tracking(true);
  return sim;
}

}  // namespace legacy
