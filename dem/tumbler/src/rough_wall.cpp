#include "dem/tumbler/rough_wall.hpp"

#include "dem/engine/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace dem {

namespace {

// Nearest-centre queries on a uniform grid.
class Grid {
 public:
  Grid(const std::vector<Vec3>& pts, double cell) : pts_(pts), cell_(cell) {
    for (std::size_t i = 0; i < pts.size(); ++i) cells_[key(pts[i])].push_back(i);
  }
  // Index of the nearest point within ±2 cells (other than `skip`); SIZE_MAX if none.
  std::size_t nearest_index(const Vec3& q, std::size_t skip = SIZE_MAX) const {
    double best = INFINITY;
    std::size_t found = SIZE_MAX;
    for_each_near(q, [&](std::size_t i, double r) {
      if (i != skip && r < best) {
        best = r;
        found = i;
      }
    });
    return found;
  }
  double nearest(const Vec3& q, std::size_t skip = SIZE_MAX) const {
    const std::size_t i = nearest_index(q, skip);
    return i == SIZE_MAX ? INFINITY : norm(pts_[i] - q);
  }
  // Indices of the points within r of q (r at most 2 cells).
  void within(const Vec3& q, double r, std::vector<std::size_t>& out) const {
    out.clear();
    for_each_near(q, [&](std::size_t i, double d) {
      if (d <= r) out.push_back(i);
    });
  }

 private:
  // f(index, distance) for every point in the ±2 cells around q.
  template <class F>
  void for_each_near(const Vec3& q, F&& f) const {
    const long cx = c(q.x), cy = c(q.y), cz = c(q.z);
    for (long a = -2; a <= 2; ++a)
      for (long b = -2; b <= 2; ++b)
        for (long d = -2; d <= 2; ++d) {
          const auto it = cells_.find(sparse_cell_key(cx + a, cy + b, cz + d));
          if (it == cells_.end()) continue;
          for (auto i : it->second) f(i, norm(pts_[i] - q));
        }
  }
  long c(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  std::uint64_t key(const Vec3& p) const { return sparse_cell_key(c(p.x), c(p.y), c(p.z)); }
  const std::vector<Vec3>& pts_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

}  // namespace

namespace {
// Spreads the points towards a hexagonal packing of spacing d: every pair closer than d is
// pushed apart along the sphere (Fibonacci points have the right density but cluster along
// their spirals, leaving holes a small particle could pass).
void relax(std::vector<Vec3>& pts, double rc, double d) {
  std::vector<Vec3> move(pts.size());
  for (int it = 0; it < 60; ++it) {
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
    auto cell = [&](double v) { return static_cast<long>(std::floor(v / d)); };
    for (std::size_t i = 0; i < pts.size(); ++i) cells[sparse_cell_key(cell(pts[i].x), cell(pts[i].y), cell(pts[i].z))].push_back(i);
    std::fill(move.begin(), move.end(), Vec3{});
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const long cx = cell(pts[i].x), cy = cell(pts[i].y), cz = cell(pts[i].z);
      for (long a = -1; a <= 1; ++a)
        for (long b = -1; b <= 1; ++b)
          for (long c = -1; c <= 1; ++c) {
            const auto f = cells.find(sparse_cell_key(cx + a, cy + b, cz + c));
            if (f == cells.end()) continue;
            for (auto j : f->second) {
              if (j == i) continue;
              const Vec3 r = pts[i] - pts[j];
              const double l = norm(r);
              if (l < d && l > 0) move[i] += r * (0.25 * (d - l) / l);
            }
          }
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec3 q = pts[i] + move[i];
      pts[i] = q * (rc / norm(q));
    }
  }
}
}  // namespace

RoughWall make_rough_wall(double R, double dw, RoughLattice lattice) {
  if (!(R > 0.0)) throw std::invalid_argument("rough wall: radius must be > 0");
  if (!(dw > 0.0 && dw < R)) throw std::invalid_argument("rough wall: d_w must be in (0, R)");
  RoughWall w;
  w.inner_radius = R;
  w.particle_radius = 0.5 * dw;
  w.centre_radius = R + 0.5 * dw;
  const double rc = w.centre_radius;
  if (lattice == RoughLattice::fibonacci) {
    const auto n = static_cast<std::size_t>(
        std::llround(4.0 * std::numbers::pi * rc * rc / (std::sqrt(3.0) / 2.0 * dw * dw)));
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    w.centres.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double x = 1.0 - 2.0 * (static_cast<double>(k) + 0.5) / static_cast<double>(n);
      const double s = std::sqrt(1.0 - x * x), phi = golden * static_cast<double>(k);
      w.centres.push_back(Vec3{x, s * std::cos(phi), s * std::sin(phi)} * rc);
    }
    relax(w.centres, rc, dw);
    return w;
  }
  // Rings about the rotation axis, a hexagonal layer's spacing apart along the meridian (√3/2 d_w):
  // K + 1 rings at polar angles kπ/K from +x, K even so that ring K/2 is the equator and ring K - k
  // is ring k mirrored. Ring k holds ceil(2πρ_k/d_w) centres (spacing at most d_w), odd rings
  // turned by half a spacing. Neighbouring rings hold different counts, so their offset runs
  // through every value around a ring: bonds lean both ways alike and the layer has no handedness.
  auto K = static_cast<long>(std::llround(std::numbers::pi * rc / (std::sqrt(3.0) / 2.0 * dw)));
  if (K % 2 != 0) ++K;
  K = std::max(K, 2L);
  std::vector<Vec3> north;  // rings 0 .. K/2 - 1 (x > 0); the equator is added once
  std::vector<Vec3> equator;
  for (long k = 0; k <= K / 2; ++k) {
    const double alpha = std::numbers::pi * static_cast<double>(k) / static_cast<double>(K);
    const double rho = rc * std::sin(alpha), x = k == K / 2 ? 0.0 : rc * std::cos(alpha);
    const long m = k == 0 ? 1 : static_cast<long>(std::ceil(2.0 * std::numbers::pi * rho / dw - 1e-9));
    const double phase = (k % 2 == 1) ? std::numbers::pi / static_cast<double>(m) : 0.0;
    for (long j = 0; j < m; ++j) {
      const double phi = phase + 2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(m);
      const Vec3 q{x, rho * std::cos(phi), rho * std::sin(phi)};
      (k == K / 2 ? equator : north).push_back(q);
    }
  }
  w.centres = north;
  for (const Vec3& q : north) w.centres.push_back({-q.x, q.y, q.z});
  w.centres.insert(w.centres.end(), equator.begin(), equator.end());
  return w;
}

Handedness rough_wall_handedness(const RoughWall& w, int hemisphere, double from, double to) {
  const double dw = 2.0 * w.particle_radius, rc = w.centre_radius;
  const Grid grid(w.centres, dw);
  Handedness h;
  double sum_im = 0.0, sum_abs = 0.0;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < w.centres.size(); ++i) {
    const Vec3& p = w.centres[i];
    const double ax = std::fabs(p.x) / rc;
    if (p.x == 0.0 || (hemisphere > 0) != (p.x > 0.0) || ax < from || ax >= to) continue;
    const Vec3 r = p / norm(p);
    Vec3 e_motion = cross(Vec3{1.0, 0.0, 0.0}, r);  // the wall's velocity direction at p
    const double len = norm(e_motion);
    if (len < 1e-3) continue;                         // at the pole the direction is undefined
    e_motion = e_motion / len;
    const Vec3 e_axial = cross(r, e_motion);          // tangent, towards +x
    grid.within(p, 1.25 * dw, near);
    double re = 0.0, im = 0.0;
    int bonds = 0;
    for (std::size_t j : near) {
      if (j == i) continue;
      const Vec3 b = w.centres[j] - p;
      const double theta = std::atan2(dot(b, e_axial), dot(b, e_motion));
      re += std::cos(6.0 * theta);
      im += std::sin(6.0 * theta);
      ++bonds;
    }
    if (bonds == 0) continue;
    re /= bonds;
    im /= bonds;
    sum_im += im;
    sum_abs += std::hypot(re, im);
    ++h.count;
  }
  if (h.count > 0) {
    h.mean_im = sum_im / static_cast<double>(h.count);
    h.mean_abs = sum_abs / static_cast<double>(h.count);
  }
  return h;
}

RoughWallStats rough_wall_stats(const RoughWall& w, std::size_t samples, unsigned seed) {
  RoughWallStats st;
  st.count = w.centres.size();
  const double dw = 2.0 * w.particle_radius;
  const Grid grid(w.centres, dw);
  st.nearest_min = INFINITY;
  for (std::size_t i = 0; i < w.centres.size(); ++i) {
    const double d = grid.nearest(w.centres[i], i);
    st.nearest_mean += d / static_cast<double>(w.centres.size());
    st.nearest_min = std::min(st.nearest_min, d);
    st.nearest_max = std::max(st.nearest_max, d);
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  auto on_sphere = [&](Vec3 v) { return v * (w.centre_radius / norm(v)); };
  std::size_t covered = 0;
  for (std::size_t k = 0; k < samples; ++k)
    covered += grid.nearest(on_sphere({gauss(rng), gauss(rng), gauss(rng)})) <= w.particle_radius ? 1 : 0;
  st.coverage = static_cast<double>(covered) / static_cast<double>(samples);
  // The largest hole, exactly: the point of the centre sphere farthest from every centre is a
  // vertex of their Voronoi diagram, i.e. the circumcentre of three centres whose circle holds no
  // other centre. Try every triple of centres within 2 d_w of each other (a hole wider than that
  // would show as coverage far below a packing's).
  double best = 0.0;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < w.centres.size(); ++i) {
    const Vec3& a = w.centres[i];
    grid.within(a, 2.0 * dw, near);
    for (std::size_t u = 0; u < near.size(); ++u) {
      if (near[u] <= i) continue;
      for (std::size_t v = u + 1; v < near.size(); ++v) {
        if (near[v] <= i) continue;
        const Vec3& b = w.centres[near[u]];
        const Vec3& c = w.centres[near[v]];
        Vec3 n = cross(b - a, c - a);
        const double len = norm(n);
        if (!(len > 0.0)) continue;
        n = n / len;
        if (dot(n, a) < 0.0) n = -n;  // the circumcentre on the same side as the three
        // The point of the sphere on the line through the circumcircle's centre, normal to it.
        const Vec3 q = n * w.centre_radius;
        const double r = norm(q - a);
        if (r > 2.0 * dw) continue;
        if (grid.nearest(q) < r * (1.0 - 1e-9)) continue;  // another centre is closer: not a vertex
        best = std::max(best, r);
      }
    }
  }
  st.largest_hole_radius = best - w.particle_radius;
  return st;
}

}  // namespace dem
