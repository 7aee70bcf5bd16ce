// Where two bodies touch and how fast their surfaces slide there (docs/contact-model.md): the
// contact point lies at a = r − δ/2 from each centre along the normal, and its velocity is the
// body's v + ω × (arm). Every force loop (scalar, SIMD pair block, sphere-wall block) calls these,
// so the three compute the same expressions in the same order.
#pragma once

#include "dem/engine/vec3.hpp"

namespace dem {

// Distance from a sphere's centre to the contact point.
inline double contact_arm(double radius, double overlap) { return radius - 0.5 * overlap; }

// Velocity of the point at `arm` from a body's centre.
inline Vec3 surface_velocity(const Vec3& v, const Vec3& w, const Vec3& arm) { return v + cross(w, arm); }

// V of the contact law for a pair: i's contact point minus j's; n points from j towards i.
inline Vec3 pair_contact_velocity(const Vec3& vi, const Vec3& wi, double ai, const Vec3& vj, const Vec3& wj,
                                  double aj, const Vec3& n) {
  return surface_velocity(vi, wi, -ai * n) - surface_velocity(vj, wj, aj * n);
}

// V for a particle on a wall whose surface moves at wall_v at the contact point; n points from
// the wall towards the particle.
inline Vec3 wall_contact_velocity(const Vec3& v, const Vec3& w, double a, const Vec3& n, const Vec3& wall_v) {
  return surface_velocity(v, w, -a * n) - wall_v;
}

}  // namespace dem
