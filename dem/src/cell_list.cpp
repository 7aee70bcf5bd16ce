#include "dem/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

namespace {
bool within(const Particles& p, std::size_t i, std::size_t j, double skin) {
  const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
  const double reach = p.radius[i] + p.radius[j] + skin;
  return dx * dx + dy * dy + dz * dz < reach * reach;
}
}  // namespace

void CellList::find_pairs(const Particles& p, double skin, std::vector<Pair>& out,
                          const std::vector<std::uint8_t>* include) {
  out.clear();
  const std::size_t n = p.size();
  if (n < 2) return;
  auto in = [&](std::size_t i) { return include == nullptr || (*include)[i] != 0; };
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double rmax = 0.0;
  const std::vector<double>* pos[3] = {&p.x, &p.y, &p.z};
  for (std::size_t i = 0; i < n; ++i) {
    if (!in(i)) continue;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], (*pos[d])[i]);
      hi[d] = std::max(hi[d], (*pos[d])[i]);
    }
    rmax = std::max(rmax, p.radius[i]);
  }
  // Cells one interaction range wide; the grid is capped near 2N cells so a few far-flung
  // particles cannot blow up memory (wider cells stay correct, only slower).
  if (!(rmax > 0.0)) return;  // nothing included
  double width = 2.0 * rmax + skin;
  auto cells_along = [&](double w, int d) {
    return static_cast<std::size_t>(std::floor((hi[d] - lo[d]) / w)) + 1;
  };
  while (cells_along(width, 0) * cells_along(width, 1) * cells_along(width, 2) > 2 * n + 64)
    width *= 1.25;
  const std::size_t nc[3] = {cells_along(width, 0), cells_along(width, 1), cells_along(width, 2)};
  const std::size_t ncell = nc[0] * nc[1] * nc[2];

  // Counting sort of particles by cell.
  cell_of_.resize(n);
  start_.assign(ncell + 1, 0);
  std::size_t counted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in(i)) {
      cell_of_[i] = UINT32_MAX;
      continue;
    }
    ++counted;
    std::size_t c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::min(nc[d] - 1, static_cast<std::size_t>(((*pos[d])[i] - lo[d]) / width));
    cell_of_[i] = static_cast<std::uint32_t>((c[2] * nc[1] + c[1]) * nc[0] + c[0]);
    ++start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  {
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    order_.resize(counted);
    for (std::size_t i = 0; i < n; ++i)
      if (cell_of_[i] != UINT32_MAX) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  for (std::size_t cz = 0; cz < nc[2]; ++cz)
    for (std::size_t cy = 0; cy < nc[1]; ++cy)
      for (std::size_t cx = 0; cx < nc[0]; ++cx) {
        const std::size_t c = (cz * nc[1] + cy) * nc[0] + cx;
        // Half of the 27-cell stencil: each pair of cells is visited once.
        for (int dz = 0; dz <= 1; ++dz)
          for (int dy = (dz ? -1 : 0); dy <= 1; ++dy)
            for (int dx = ((dz || dy) ? -1 : 0); dx <= 1; ++dx) {
              const long ox = static_cast<long>(cx) + dx, oy = static_cast<long>(cy) + dy,
                         oz = static_cast<long>(cz) + dz;
              if (ox < 0 || oy < 0 || ox >= static_cast<long>(nc[0]) ||
                  oy >= static_cast<long>(nc[1]) || oz >= static_cast<long>(nc[2]))
                continue;
              const std::size_t o = (static_cast<std::size_t>(oz) * nc[1] +
                                     static_cast<std::size_t>(oy)) * nc[0] +
                                    static_cast<std::size_t>(ox);
              const bool same = (o == c);
              for (std::uint32_t a = start_[c]; a < start_[c + 1]; ++a)
                for (std::uint32_t b = same ? a + 1 : start_[o]; b < start_[o + 1]; ++b) {
                  const std::uint32_t i = order_[a], j = order_[b];
                  if (within(p, i, j, skin)) out.push_back({std::min(i, j), std::max(i, j)});
                }
            }
      }
  std::sort(out.begin(), out.end());
}

std::vector<Pair> find_pairs_brute_force(const Particles& p, double skin) {
  std::vector<Pair> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (within(p, i, j, skin))
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
  return out;
}

}  // namespace dem
