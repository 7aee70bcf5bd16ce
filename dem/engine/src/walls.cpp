#include "dem/engine/walls.hpp"

#include <cmath>

#include "dem/engine/contact/kinematics.hpp"

namespace dem {

std::optional<WallTouch> touch(const FlatWall& w, const Vec3& c, double r) {
  const double dist = dot(c - w.point, w.normal);
  const double overlap = r - dist;
  if (overlap <= 0.0) return std::nullopt;
  const Vec3 cp = c - contact_arm(r, overlap) * w.normal;
  return WallTouch{w.normal, overlap, cp, w.velocity, w.friction};
}

std::optional<WallTouch> touch(const SphereWall& w, const Vec3& c, double r) {
  const Vec3 d = c - w.centre;
  const double dist = norm(d);
  const double overlap = dist + r - w.radius;
  if (overlap <= 0.0) return std::nullopt;
  // Inward normal: from the shell towards the centre of the sphere. A particle exactly at the
  // centre cannot touch a shell larger than itself, so dist > 0 here.
  const Vec3 n = -d / dist;
  const Vec3 cp = c - contact_arm(r, overlap) * n;
  const Vec3 rel = cp - w.centre;
  const Vec3 vw = cross(Vec3{w.omega_x, 0.0, 0.0}, rel);
  return WallTouch{n, overlap, cp, vw, w.friction};
}

}  // namespace dem
