// RapidCheck generators for contact states.
#pragma once

#include <rapidcheck.h>

#include <cmath>

#include "dem/engine/particles.hpp"
#include "dem/engine/vec3.hpp"

namespace testgen {

// Uniform over [lo, hi]: at nominal size, since inRange shrinks towards its lower end at small
// sizes and would otherwise start every run at lo.
inline double uniform(double lo, double hi) {
  const int k = *rc::gen::resize(rc::kNominalSize, rc::gen::inRange(0, (1 << 20) + 1));
  return lo + (hi - lo) * k / double(1 << 20);
}
inline dem::Vec3 vec(double scale) {
  return {uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale)};
}
inline dem::Vec3 unit() {
  const double z = uniform(-1.0, 1.0), phi = uniform(0.0, 2.0 * M_PI);
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// Two free spheres in contact (overlap up to 5 % of the smaller radius), with random
// velocities and spins: the state of a pair in the middle of a collision.
inline dem::Particles touching_pair() {
  dem::Particles p;
  const double r1 = uniform(0.5e-3, 2e-3), r2 = uniform(0.5e-3, 2e-3);
  const double overlap = uniform(1e-7, 0.05 * std::min(r1, r2));
  const dem::Vec3 c1 = vec(0.01);
  const dem::Vec3 n = unit();
  p.add(c1, r1, 1308.0, 0);
  p.add(c1 - (r1 + r2 - overlap) * n, r2, uniform(500.0, 3000.0), 1);
  for (std::size_t i = 0; i < 2; ++i) {
    p.set_velocity(i, vec(1.0));
    p.set_spin(i, vec(500.0));
  }
  return p;
}

}  // namespace testgen
