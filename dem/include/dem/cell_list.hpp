// O(N) neighbour search on a uniform grid of cells at least one interaction range wide.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/particles.hpp"

namespace dem {

struct Pair {
  std::uint32_t i, j;  // i < j
  friend bool operator==(const Pair&, const Pair&) = default;
  friend auto operator<=>(const Pair&, const Pair&) = default;
};

class CellList {
 public:
  // All pairs with |r_i − r_j| < r_i + r_j + skin, each once with i < j, in a canonical order
  // (sorted), so the force sum has the same order whatever the cell layout. With `include`,
  // only particles i with include[i] != 0 take part.
  void find_pairs(const Particles& p, double skin, std::vector<Pair>& out,
                  const std::vector<std::uint8_t>* include = nullptr);

 private:
  std::vector<std::uint32_t> cell_of_, start_, order_;
};

// A hash key for cell (a, b, c) of an unbounded grid (21 bits a coordinate, wrapping far out):
// for sparse grids kept in hash maps (rough-wall geometry, which wall particles are near the bed).
inline std::uint64_t sparse_cell_key(long a, long b, long c) {
  return (static_cast<std::uint64_t>(a & 0x1FFFFF) << 42) |
         (static_cast<std::uint64_t>(b & 0x1FFFFF) << 21) | static_cast<std::uint64_t>(c & 0x1FFFFF);
}

// The same pairs by the O(N²) search, for testing the cell list.
std::vector<Pair> find_pairs_brute_force(const Particles& p, double skin);

}  // namespace dem
