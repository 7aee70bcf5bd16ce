// What a case will cost, from the case alone, before anything is allocated: particles, memory
// and steps (docs/reliability.md). A run refuses a case that cannot fit this machine's memory.
#pragma once

#include <cstdint>
#include <string>

#include "dem/tumbler/case.hpp"

namespace dem {

struct RunCost {
  double free_particles = 0, wall_particles = 0;
  double settle_steps = 0, rotation_steps = 0;
  // Bytes held in memory: per particle (state, neighbour pairs and their histories, the lanes'
  // forces, the drift tracker), the time series (one value per series per sample, for the
  // settled test), the averaged trajectories (one turn of samples per start point).
  double particle_bytes = 0, series_bytes = 0, trajectory_bytes = 0;
  double bytes() const { return particle_bytes + series_bytes + trajectory_bytes; }
  std::string describe() const;  // one line for the log
};

// Bytes per particle and the fixed part, measured on runs of 2.5·10³ to 3·10⁴ particles (peak
// resident size against particle count; docs/reliability.md) and rounded up.
inline constexpr double kBytesPerParticle = 4096, kBaseBytes = 64e6;

RunCost estimate_cost(const Case& c);

// Memory this machine has for a run: MemAvailable from /proc/meminfo (0 where unknown).
double available_memory_bytes();

// Throws CaseError when the case gives no particles of a species (before anything is filled).
void check_makes_a_scene(const Case& c);

// Throws CaseError when `cost` exceeds `available` bytes (ignored when 0), naming what is needed,
// what is there and the keys that drive the largest part.
void check_fits_memory(const RunCost& cost, double available);

}  // namespace dem
