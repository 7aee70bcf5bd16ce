// Analytic walls. A wall is geometry only: it supplies the contact normal, the overlap, the
// contact point and the wall's velocity there (ω × r for a rotating wall); the force comes from
// the same ContactLaw as particle pairs, with m_eff = m_i (infinite wall mass).
#pragma once

#include <optional>
#include <variant>

#include "dem/engine/vec3.hpp"

namespace dem {

// The half-space side a particle lives on is the side the normal points into.
struct FlatWall {
  Vec3 point;         // a point on the plane
  Vec3 normal;        // unit normal pointing into the particle region
  Vec3 velocity;      // in-plane velocity of the wall surface (sliding belt); zero if fixed
  double friction = 0.7;
};

// The inside of a sphere, optionally rotating about the x axis through its centre.
struct SphereWall {
  Vec3 centre;
  double radius = 0.07;
  double omega_x = 0.0;  // rad/s, about +x
  double friction = 0.7;
};

using Wall = std::variant<FlatWall, SphereWall>;

struct WallTouch {
  Vec3 normal;        // unit, from the wall towards the particle centre
  double overlap;     // > 0
  Vec3 contact_point; // midway through the overlap
  Vec3 wall_velocity; // velocity of the wall surface at the contact point
  double friction;
};

// Contact of a sphere (centre, radius) with a wall; nullopt when they do not touch.
std::optional<WallTouch> touch(const FlatWall& w, const Vec3& centre, double radius);
std::optional<WallTouch> touch(const SphereWall& w, const Vec3& centre, double radius);
inline std::optional<WallTouch> touch(const Wall& w, const Vec3& centre, double radius) {
  return std::visit([&](const auto& wall) { return touch(wall, centre, radius); }, w);
}

}  // namespace dem
