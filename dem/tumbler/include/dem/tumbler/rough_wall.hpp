// The rough tumbler wall: a closely packed monolayer of fixed spheres of diameter d_w whose
// centres lie on the sphere of radius R + d_w/2. Their inner envelope is the sphere of radius R,
// so R (the case's radius) is the surface the flowing particles touch, for both wall kinds; the
// fill fraction and the R of the segregation index refer to it.
#pragma once

#include <vector>

#include "dem/engine/vec3.hpp"

namespace dem {

struct RoughWall {
  double inner_radius = 0.0;     // R
  double particle_radius = 0.0;  // d_w / 2
  double centre_radius = 0.0;    // R + d_w/2
  std::vector<Vec3> centres;
};

// How the centres are laid out (case key tumbler.wall_lattice):
// - rings (the default): rings about the rotation axis, a hexagonal layer's spacing apart, the
//   layer exactly symmetric under x -> -x as the tumbler is, and without handedness.
// - fibonacci: the wall of runs before the key existed. N = round(4π R_c² / ((√3/2) d_w²)) centres
//   (a hexagonal packing's count) on a Fibonacci lattice about the axis, relaxed (pairs closer
//   than d_w pushed apart along the sphere). Its hexagonal rows lean the same way on both
//   hemispheres: a screw about the axis it turns on (tests/scene, RoughWall.*Screw*;
//   docs/tumbler-scene.md, "Rough wall").
// Both: neighbours at 0.85-1 d_w, no hole a flowing particle passes (tests/scene). Deterministic.
enum class RoughLattice { rings, fibonacci };

RoughWall make_rough_wall(double inner_radius, double wall_particle_diameter,
                          RoughLattice lattice = RoughLattice::rings);

// Local handedness of the layer: per centre, ψ6 = mean of exp(6iθ) over its neighbours within
// 1.25 d_w, θ the bond's angle on the tangent plane from the direction of the wall's motion about
// x (towards +x positive). Im ψ6 changes sign under x -> -x: a layer whose mean Im ψ6 has the same
// sign on both hemispheres is a screw. Returned: mean Im ψ6 and mean |ψ6| of the centres whose
// |x|/R_c lies in [from, to) on the hemisphere of the given sign (+1 or -1; x = 0 is in neither).
struct Handedness {
  double mean_im = 0.0, mean_abs = 0.0;
  std::size_t count = 0;
};
Handedness rough_wall_handedness(const RoughWall& w, int hemisphere, double from, double to);

struct RoughWallStats {
  std::size_t count = 0;
  double nearest_mean = 0.0, nearest_min = 0.0, nearest_max = 0.0;  // centre spacing [m]
  double coverage = 0.0;  // share of the centre sphere within d_w/2 of a centre (hex: 0.907)
  // Radius of the largest sphere that can pass through the layer: max over the centre sphere of
  // (distance to the nearest centre) − d_w/2. A flowing particle smaller than this could escape.
  double largest_hole_radius = 0.0;
};
// Coverage from `samples` random points (deterministic for a given seed); the largest hole
// exactly, from the circumcentres of the triples of centres whose circles hold no other centre
// (the vertices of their Voronoi diagram on the centre sphere).
RoughWallStats rough_wall_stats(const RoughWall& w, std::size_t samples = 200000,
                                unsigned seed = 1);

}  // namespace dem
