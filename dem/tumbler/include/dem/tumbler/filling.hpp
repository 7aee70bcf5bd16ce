// A randomly mixed loose bed of the case's two species, to be settled under gravity.
//
// The target solid volume is packing_fraction · f · (4/3)πR³, split by volume share; counts are
// that volume over the mean particle volume, E[d³]π/6 with d uniform in d(1 ± p). Particles go
// into cubic blocks that hold one large or k³ small ones (k = 2 for 2 + 4 mm), blocks inside the
// sphere taken lowest first, the species of each block drawn at random: a mixed start at the
// scale of one large particle, loose enough (solid fraction ≈ 0.45) to fill up to f ≈ 0.75.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/tumbler/case.hpp"
#include "dem/engine/particles.hpp"
#include "dem/engine/species.hpp"

namespace dem {

struct BedCounts {
  std::size_t small = 0, large = 0;
};
// With particles.trim_to_fill the counts hold this much more solid, to be trimmed once settled
// (scene.hpp: trim_to_fill).
inline constexpr double kTrimSurplus = 0.15;
BedCounts bed_counts(const Case& c);

// The loose bed's blocks in placing order (species drawn at random), each with its particles'
// offsets from the block's centre: the same bed whatever the centres turn out to be.
struct LooseBlocks {
  struct Member {
    Vec3 lattice, jitter;  // small particles: their site in the block, then a random shift
    double diameter;
    int kind;
  };
  struct Block {
    std::vector<Member> members;
  };
  double block = 0;  // edge [m]
  std::vector<Block> blocks;
};
LooseBlocks loose_blocks(const Case& c, std::uint64_t seed);

// Adds to `bed` blocks first, first + 1, ... at the lowest free sites inside the sphere whose
// lower face lies at or above z_floor, as many as fit; returns how many it placed.
std::size_t place_blocks(Particles& bed, const LooseBlocks& blocks, std::size_t first, const Case& c,
                         double z_floor);

// All blocks at once. Throws std::invalid_argument if they do not fit in the tumbler; high fills
// are poured in stages instead (scene.hpp, pour_loose_bed).
Particles fill_loose_bed(const Case& c, std::uint64_t seed);

}  // namespace dem
