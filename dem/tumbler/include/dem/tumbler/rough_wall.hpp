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

// Centres on a Fibonacci lattice, N = round(4π R_c² / ((√3/2) d_w²)), the count of a hexagonal
// packing of touching spheres on that area, then relaxed (pairs closer than d_w pushed apart
// along the sphere): a jammed layer, mean nearest-neighbour spacing 0.91-0.92 d_w (tests/scene).
RoughWall make_rough_wall(double inner_radius, double wall_particle_diameter);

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
