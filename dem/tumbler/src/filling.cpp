#include "dem/tumbler/filling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

namespace {
// E[d³] for d uniform in d0(1 ± p).
double mean_cube(double d0, double p) {
  const double a = d0 * (1 - p), b = d0 * (1 + p);
  if (p == 0.0) return d0 * d0 * d0;
  return (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
}
double mean_volume(const Species& s) { return std::numbers::pi / 6.0 * mean_cube(s.diameter, s.polydispersity); }

// Block centres entirely inside the sphere whose lower face lies at or above z_floor, lowest
// first (ties broken by position for determinism). By the block's circumscribed sphere; with
// by_corner, by its farthest corner, which admits the blocks along the wall as well.
std::vector<Vec3> block_sites(double radius, double block, bool by_corner, double z_floor) {
  std::vector<Vec3> blocks;
  const int m = static_cast<int>(std::ceil(radius / block));
  const double reach = by_corner ? 0.99 * radius : radius - 0.5 * std::sqrt(3.0) * block - 0.01 * radius;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int l = -m; l <= m; ++l) {
        const Vec3 b{i * block, j * block, l * block};
        const Vec3 corner{std::fabs(b.x) + 0.5 * block, std::fabs(b.y) + 0.5 * block, std::fabs(b.z) + 0.5 * block};
        if ((by_corner ? norm(corner) : norm(b)) <= reach && b.z - 0.5 * block >= z_floor) blocks.push_back(b);
      }
  std::sort(blocks.begin(), blocks.end(), [](const Vec3& a, const Vec3& b) {
    if (a.z != b.z) return a.z < b.z;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });
  return blocks;
}
}  // namespace

BedCounts bed_counts(const Case& c) {
  const double solid = (c.trim_to_fill ? 1.0 + kTrimSurplus : 1.0) * c.packing_fraction * c.fill * 4.0 / 3.0 *
                       std::numbers::pi * std::pow(c.radius, 3);
  return {static_cast<std::size_t>(std::llround(c.small.volume_share * solid / mean_volume(c.small))),
          static_cast<std::size_t>(std::llround(c.large.volume_share * solid / mean_volume(c.large)))};
}

LooseBlocks loose_blocks(const Case& c, std::uint64_t seed) {
  const BedCounts n = bed_counts(c);
  const double ds = c.small.diameter * (1 + c.small.polydispersity);
  const double dl = c.large.diameter * (1 + c.large.polydispersity);
  const double site = 1.02 * ds;  // one small particle
  const int k = std::max(1, static_cast<int>(std::floor(1.02 * dl / site + 1e-9)));
  LooseBlocks out;
  out.block = std::max(1.02 * dl, k * site);
  const std::size_t small_blocks = (n.small + k * k * k - 1) / static_cast<std::size_t>(k * k * k);

  std::mt19937_64 rng(seed);
  std::vector<int> kinds(n.large, kLarge);
  kinds.insert(kinds.end(), small_blocks, kSmall);
  std::shuffle(kinds.begin(), kinds.end(), rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto diameter = [&](const Species& s) { return s.diameter * (1 + s.polydispersity * (2 * u(rng) - 1)); };
  auto jitter = [&](double room) { return (u(rng) - 0.5) * std::max(room, 0.0); };
  std::size_t small_left = n.small;
  for (const int kind : kinds) {
    LooseBlocks::Block b;
    if (kind == kLarge) {
      const double d = diameter(c.large), room = out.block - d;
      b.members.push_back({{}, Vec3{jitter(room), jitter(room), jitter(room)}, d, kLarge});
    } else {
      for (int a = 0; a < k && small_left > 0; ++a)
        for (int bb = 0; bb < k && small_left > 0; ++bb)
          for (int cc = 0; cc < k && small_left > 0; ++cc, --small_left) {
            const double d = diameter(c.small), room = site - d;
            const Vec3 lattice{(a + 0.5 - 0.5 * k) * site, (bb + 0.5 - 0.5 * k) * site, (cc + 0.5 - 0.5 * k) * site};
            b.members.push_back({lattice, Vec3{jitter(room), jitter(room), jitter(room)}, d, kSmall});
          }
    }
    out.blocks.push_back(std::move(b));
  }
  return out;
}

std::size_t place_blocks(Particles& bed, const LooseBlocks& blocks, std::size_t first, const Case& c,
                         double z_floor) {
  std::vector<Vec3> sites = block_sites(c.radius, blocks.block, false, z_floor);
  // If the circumscribed spheres leave too few (high fills), the corner test admits the blocks
  // along the wall as well (so the beds of lower fills are the same as before this test existed).
  if (sites.size() < blocks.blocks.size() - first) sites = block_sites(c.radius, blocks.block, true, z_floor);
  const std::size_t n = std::min(sites.size(), blocks.blocks.size() - first);
  for (std::size_t b = 0; b < n; ++b) {
    const Vec3 centre = sites[b];
    for (const auto& m : blocks.blocks[first + b].members) {
      const Vec3 s = m.kind == kLarge ? centre : centre + m.lattice;
      bed.add(s + m.jitter, 0.5 * m.diameter, c.density, m.kind);
    }
  }
  return n;
}

Particles fill_loose_bed(const Case& c, std::uint64_t seed) {
  const LooseBlocks blocks = loose_blocks(c, seed);
  Particles p;
  const std::size_t placed = place_blocks(p, blocks, 0, c, -2.0 * c.radius);
  if (placed < blocks.blocks.size())
    throw std::invalid_argument(
        "fill = " + std::to_string(c.fill) + ": the loose start needs " + std::to_string(blocks.blocks.size()) +
        " blocks of " + std::to_string(blocks.block * 1e3) + " mm but only " + std::to_string(placed) +
        " fit in the tumbler at once (pour_loose_bed places them in stages)");
  return p;
}

}  // namespace dem
