// A randomly mixed loose bed of the case's two species, to be settled under gravity.
//
// The target solid volume is packing_fraction · f · (4/3)πR³, split by volume share; counts are
// that volume over the mean particle volume, E[d³]π/6 with d uniform in d(1 ± p). Particles go
// into cubic blocks that hold one large or k³ small ones (k = 2 for 2 + 4 mm), blocks inside the
// sphere taken lowest first, the species of each block drawn at random: a mixed start at the
// scale of one large particle, loose enough (solid fraction ≈ 0.45) to fill up to f ≈ 0.75.
#pragma once

#include <cstdint>

#include "dem/case.hpp"
#include "dem/particles.hpp"

namespace dem {

constexpr int kSmall = 0, kLarge = 1, kWall = -1;  // species ids

struct BedCounts {
  std::size_t small = 0, large = 0;
};
// With particles.trim_to_fill the counts hold this much more solid, to be trimmed once settled
// (scene.hpp: trim_to_fill).
inline constexpr double kTrimSurplus = 0.15;
BedCounts bed_counts(const Case& c);

// Throws std::invalid_argument if the loose bed does not fit in the tumbler.
Particles fill_loose_bed(const Case& c, std::uint64_t seed);

}  // namespace dem
