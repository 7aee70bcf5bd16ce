// O(N) neighbour search on a uniform grid of cells at least one interaction range wide.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/engine/particles.hpp"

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
  // Part k takes a run of cells holding the k-th share of the candidate tests (a dense bottom
  // and a loose top get equal work, not equal particles).
  void find_part(double skin, int part, int parts, std::vector<Pair>& out) const;

 private:
  // f(o) for cell c itself and each cell o of its half stencil (13 of the 26 around it, so that
  // each pair of cells is visited once), in a fixed order.
  template <class F>
  void for_half_stencil(std::size_t c, F&& f) const {
    const std::size_t cx = c % nc_[0], cy = (c / nc_[0]) % nc_[1], cz = c / (nc_[0] * nc_[1]);
    for (int dz = 0; dz <= 1; ++dz)
      for (int dy = (dz ? -1 : 0); dy <= 1; ++dy)
        for (int dx = ((dz || dy) ? -1 : 0); dx <= 1; ++dx) {
          const long ox = static_cast<long>(cx) + dx, oy = static_cast<long>(cy) + dy,
                     oz = static_cast<long>(cz) + dz;
          if (ox < 0 || oy < 0 || ox >= static_cast<long>(nc_[0]) || oy >= static_cast<long>(nc_[1]) ||
              oz >= static_cast<long>(nc_[2]))
            continue;
          f((static_cast<std::size_t>(oz) * nc_[1] + static_cast<std::size_t>(oy)) * nc_[0] +
            static_cast<std::size_t>(ox));
        }
  }
  std::vector<std::uint32_t> cell_of_, start_, order_;
  std::vector<std::uint64_t> tests_before_;  // candidate tests in cells [0, c): the parts' split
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
