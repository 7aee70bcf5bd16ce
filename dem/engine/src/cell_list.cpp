#include "dem/engine/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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
  bin(p, skin, include);
  find_part(skin, 0, 1, out);
  std::sort(out.begin(), out.end());
}

void CellList::bin(const Particles& p, double skin, const std::vector<std::uint8_t>* include) {
  counted_ = 0;
  const std::size_t n = p.size();
  if (n < 2) return;
  auto in = [&](std::size_t i) { return include == nullptr || (*include)[i] != 0; };
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double rmax = 0.0;
  const std::vector<double>* pos[3] = {&p.x, &p.y, &p.z};
  for (std::size_t i = 0; i < n; ++i) {
    if (!in(i)) continue;
    for (int d = 0; d < 3; ++d) {
      // A non-finite position has no cell (it would index far out of the grid): a clear error
      // instead, which the run's monitors would otherwise have reported at their next sample.
      if (!std::isfinite((*pos[d])[i]))
        throw std::runtime_error("neighbour search: particle " + std::to_string(i) + " has a non-finite position");
      lo[d] = std::min(lo[d], (*pos[d])[i]);
      hi[d] = std::max(hi[d], (*pos[d])[i]);
    }
    rmax = std::max(rmax, p.radius[i]);
  }
  // Cells one interaction range wide; the grid is capped near 2N cells so a few far-flung
  // particles cannot blow up memory (wider cells stay correct, only slower).
  if (!(rmax > 0.0)) return;  // nothing included (counted_ = 0)
  double width = 2.0 * rmax + skin;
  auto cells_along = [&](double w, int d) {
    return static_cast<std::size_t>(std::floor((hi[d] - lo[d]) / w)) + 1;
  };
  while (cells_along(width, 0) * cells_along(width, 1) * cells_along(width, 2) > 2 * n + 64)
    width *= 1.25;
  for (int d = 0; d < 3; ++d) nc_[d] = cells_along(width, d);
  const std::size_t* nc = nc_;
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

  // Candidate tests per cell, as find_part makes them: its own pairs and those with the cells of
  // its half stencil.
  tests_before_.assign(ncell + 1, 0);
  for (std::size_t c = 0; c < ncell; ++c) {
    const std::uint64_t here = start_[c + 1] - start_[c];
    std::uint64_t tests = 0;
    if (here > 0) {
      tests = here * (here - 1) / 2;
      for_half_stencil(c, [&](std::size_t o) {
        if (o != c) tests += here * (start_[o + 1] - start_[o]);
      });
    }
    tests_before_[c + 1] = tests_before_[c] + tests;
  }

  // Positions and radii in cell order, so the inner loop reads contiguous memory; the test is
  // within()'s expression term by term ((x_i − x_j)² is the same number either way round).
  xs_.resize(counted); ys_.resize(counted); zs_.resize(counted); rs_.resize(counted);
  for (std::size_t a = 0; a < counted; ++a) {
    const std::uint32_t i = order_[a];
    xs_[a] = p.x[i]; ys_[a] = p.y[i]; zs_[a] = p.z[i]; rs_[a] = p.radius[i];
  }
  counted_ = counted;
}

void CellList::find_part(double skin, int part, int parts, std::vector<Pair>& out) const {
  // Part k takes the cells holding the k-th share of the candidate tests (cells in index order);
  // the half stencil reaches ahead into other parts' cells, read only.
  out.clear();
  if (counted_ < 2) return;
  const std::size_t ncell = nc_[0] * nc_[1] * nc_[2];
  const std::uint64_t total = tests_before_[ncell];
  const auto cell_at = [&](int k) {  // the first cell with at least the k-th share before it
    if (k == 0) return std::size_t{0};
    if (k == parts) return ncell;
    const std::uint64_t share = total * static_cast<std::uint64_t>(k) / static_cast<std::uint64_t>(parts);
    return static_cast<std::size_t>(
        std::lower_bound(tests_before_.begin(), tests_before_.begin() + ncell, share) - tests_before_.begin());
  };
  const std::size_t c_begin = cell_at(part), c_end = cell_at(part + 1);
  const double* __restrict xs = xs_.data();
  const double* __restrict ys = ys_.data();
  const double* __restrict zs = zs_.data();
  const double* __restrict rs = rs_.data();
  std::vector<std::uint32_t> hit;
  for (std::size_t c = c_begin; c < c_end; ++c) {
    if (start_[c] == start_[c + 1]) continue;
    for_half_stencil(c, [&](std::size_t o) {
      const bool same = (o == c);
      const std::uint32_t o1 = start_[o + 1];
      if (hit.size() < o1 - start_[o]) hit.resize(o1 - start_[o]);
      for (std::uint32_t a = start_[c]; a < start_[c + 1]; ++a) {
        const double xa = xs[a], ya = ys[a], za = zs[a], ra = rs[a];
        // Branch-free: every candidate is written, the count moves on for a hit.
        std::size_t nh = 0;
        for (std::uint32_t b = same ? a + 1 : start_[o]; b < o1; ++b) {
          const double ddx = xa - xs[b], ddy = ya - ys[b], ddz = za - zs[b];
          const double reach = ra + rs[b] + skin;
          hit[nh] = b;
          nh += ddx * ddx + ddy * ddy + ddz * ddz < reach * reach ? 1 : 0;
        }
        const std::uint32_t i = order_[a];
        for (std::size_t h = 0; h < nh; ++h) {
          const std::uint32_t j = order_[hit[h]];
          out.push_back({std::min(i, j), std::max(i, j)});
        }
      }
    });
  }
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
