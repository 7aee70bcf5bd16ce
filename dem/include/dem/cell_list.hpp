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
  // The same in parts, for threads: bin() once, then find_part(k, parts) for k < parts (each
  // into its own vector, in any order); the union of the parts, sorted, is find_pairs().
  void bin(const Particles& p, double skin, const std::vector<std::uint8_t>* include = nullptr);
  void find_part(double skin, int part, int parts, std::vector<Pair>& out) const;

 private:
  std::vector<std::uint32_t> cell_of_, start_, order_;
  std::vector<double> xs_, ys_, zs_, rs_;  // in cell order
  std::size_t nc_[3] = {0, 0, 0}, counted_ = 0;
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
