#include "dem/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "dem/engine/species.hpp"

namespace dem {

namespace {
bool flowing(const Particles& p, std::size_t i) { return !p.fixed(i) && p.species[i] >= 0; }
double volume(const Particles& p, std::size_t i) { return 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3); }
}  // namespace

double segregation_index(const Particles& p, double R) {
  double sx[2] = {0, 0}, sv[2] = {0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const int s = p.species[i] == kLarge ? 1 : 0;
    const double v = volume(p, i);
    sx[s] += std::fabs(p.x[i]) * v;
    sv[s] += v;
  }
  if (sv[0] == 0 || sv[1] == 0) return NAN;
  return (sx[1] / sv[1] - sx[0] / sv[0]) / R;
}

std::vector<double> uniform_planes(double a, double b, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)] = a + (b - a) * (k + 0.5) / n;
  return x;
}

AxialProfile axial_profile(const Particles& p, const std::vector<double>& planes) {
  AxialProfile out;
  out.x = planes;
  const std::size_t n = planes.size();
  std::vector<double> as(n, 0.0), al(n, 0.0);
  // Planes are sorted: each particle touches the contiguous range |x_k − x_i| < r_i.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const double r = p.radius[i];
    auto k = static_cast<std::size_t>(std::lower_bound(planes.begin(), planes.end(), p.x[i] - r) - planes.begin());
    for (; k < n && planes[k] < p.x[i] + r; ++k) {
      const double dx = planes[k] - p.x[i];
      const double area = std::numbers::pi * (r * r - dx * dx);
      if (area <= 0) continue;
      (p.species[i] == kLarge ? al : as)[k] += area;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double tot = as[k] + al[k];
    out.solid_area.push_back(tot);
    out.c_small.push_back(tot > 0 ? as[k] / tot : NAN);
    out.c_large.push_back(tot > 0 ? al[k] / tot : NAN);
  }
  return out;
}

Vec3 FreeSurface::normal() const {
  const double b = angle_deg * std::numbers::pi / 180.0;
  return {0.0, -std::sin(b), std::cos(b)};
}
Vec3 FreeSurface::downhill() const {
  const double b = angle_deg * std::numbers::pi / 180.0;
  const Vec3 along{0.0, std::cos(b), std::sin(b)};  // along the surface, towards +y
  return b > 0 ? -along : along;
}
double FreeSurface::depth(const Vec3& q) const {
  return dot(Vec3{0.0, 0.0, z0} - q, normal());
}

FreeSurface fit_free_surface(const Particles& p, double R) {
  // Slices of y across the bed; in each, the mean top (z + r) of the three highest particles.
  const int nbins = 24;
  std::vector<std::vector<double>> tops(nbins);
  double ymin = INFINITY, ymax = -INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (flowing(p, i) && std::fabs(p.x[i]) < 0.5 * R) {
      ymin = std::min(ymin, p.y[i]);
      ymax = std::max(ymax, p.y[i]);
    }
  FreeSurface s;
  if (!(ymax > ymin)) return s;
  // Keep away from the wall, where the surface bends: the middle 70 % of the y range.
  const double a = ymin + 0.15 * (ymax - ymin), b = ymax - 0.15 * (ymax - ymin);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i) || std::fabs(p.x[i]) >= 0.5 * R || p.y[i] < a || p.y[i] >= b) continue;
    const int k = std::min(nbins - 1, static_cast<int>((p.y[i] - a) / (b - a) * nbins));
    tops[static_cast<std::size_t>(k)].push_back(p.z[i] + p.radius[i]);
  }
  double sy = 0, sz = 0, syy = 0, syz = 0, n = 0;
  for (int k = 0; k < nbins; ++k) {
    auto& t = tops[static_cast<std::size_t>(k)];
    if (t.size() < 3) continue;
    std::partial_sort(t.begin(), t.begin() + 3, t.end(), std::greater<>());
    const double z = (t[0] + t[1] + t[2]) / 3.0, y = a + (k + 0.5) * (b - a) / nbins;
    sy += y; sz += z; syy += y * y; syz += y * z; n += 1;
  }
  if (n < 4) return s;
  const double slope = (n * syz - sy * sz) / (n * syy - sy * sy);
  s.z0 = (sz - slope * sy) / n;
  s.angle_deg = std::atan(slope) * 180.0 / std::numbers::pi;
  s.valid = true;
  return s;
}

double fill_below(double h, double R) {
  const double eta = std::clamp(h / R, -1.0, 1.0);
  return (1 + eta) * (1 + eta) * (2 - eta) / 4.0;
}

namespace {
// Volume of a sphere of radius r, centre at depth c, between depths a < b.
double volume_between(double r, double c, double a, double b) {
  const auto F = [r](double t) {
    t = std::clamp(t, -r, r);
    return std::numbers::pi * (r * r * t - t * t * t / 3.0);
  };
  return F(b - c) - F(a - c);
}
}  // namespace

BulkSurface bulk_surface(const Particles& p, const FreeSurface& s, double R) {
  BulkSurface out;
  out.z0 = s.z0;
  double d = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (flowing(p, i)) d = std::max(d, 2.0 * p.radius[i]);
  if (!s.valid || d == 0.0) return out;
  const Vec3 n = s.normal(), t = s.downhill(), o{0.0, 0.0, s.z0};
  const double on = dot(o, n), ot = dot(o, t);
  const double half_chord = std::sqrt(std::max(0.0, R * R - on * on));
  const double X = 0.25 * R, U = 0.25 * half_chord;
  const double s1 = d, s2 = 3.0 * d;  // whole layers of a lattice of spacing d: exact for it
  // The column's deepest corner (|x| = X, |u| = U, depth s2) must stay d/2 inside the tumbler:
  // |o + u t − s n|² + X² ≤ (R − d/2)², with o = (on) n + (ot) t.
  const double reach2 = (on - s2) * (on - s2) + (std::fabs(ot) + U) * (std::fabs(ot) + U) + X * X;
  if (reach2 > (R - 0.5 * d) * (R - 0.5 * d)) return out;
  double above = 0.0, window = 0.0, count = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const Vec3 q = p.position(i);
    if (std::fabs(q.x) >= X || std::fabs(dot(q - o, t)) >= U) continue;
    const double c = s.depth(q), r = p.radius[i];
    above += volume_between(r, c, -INFINITY, s1);
    window += volume_between(r, c, s1, s2);
    count += 1.0;
  }
  const double area = 4.0 * X * U;
  out.solid_fraction = window / (area * (s2 - s1));
  if (count < 10.0 || !(out.solid_fraction > 0.0)) return out;
  out.shift = s1 - above / (area * out.solid_fraction);
  out.z0 = s.z0 - out.shift / n.z;
  out.valid = true;
  return out;
}

namespace {
// Mean downhill velocity in depth bins along the surface normal through the centre.
std::map<int, std::pair<double, int>> depth_profile(const Particles& p, const FreeSurface& s, double bin, double half_width) {
  std::map<int, std::pair<double, int>> prof;
  const Vec3 t = s.downhill();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const Vec3 q = p.position(i);
    const double along = dot(q - Vec3{0, 0, s.z0}, t);
    if (std::fabs(q.x) > half_width || std::fabs(along) > half_width) continue;
    const int k = static_cast<int>(std::floor(s.depth(q) / bin));
    auto& e = prof[k];
    e.first += dot(p.velocity(i), t);
    e.second += 1;
  }
  return prof;
}
}  // namespace

double flowing_layer_thickness(const Particles& p, const FreeSurface& s, double bin) {
  if (!s.valid) return NAN;
  const auto prof = depth_profile(p, s, bin, 4.0 * bin);
  double prev_depth = NAN, prev_u = NAN;
  for (const auto& [k, e] : prof) {
    if (k < 0 || e.second < 3) continue;
    const double depth = (k + 0.5) * bin, u = e.first / e.second;
    if (!std::isnan(prev_u) && prev_u > 0 && u <= 0)
      return prev_depth + (depth - prev_depth) * prev_u / (prev_u - u);
    prev_depth = depth;
    prev_u = u;
  }
  return NAN;
}

double surface_velocity(const Particles& p, const FreeSurface& s, double layer) {
  if (!s.valid) return NAN;
  const Vec3 t = s.downhill();
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const Vec3 q = p.position(i);
    if (std::fabs(q.x) > 4 * layer || std::fabs(dot(q - Vec3{0, 0, s.z0}, t)) > 4 * layer) continue;
    if (s.depth(q) > layer) continue;
    sum += dot(p.velocity(i), t);
    ++n;
  }
  return n ? sum / n : NAN;
}

double radial_segregation(const Particles& p, const FreeSurface& s, double layer) {
  if (!s.valid) return NAN;
  double top_l = 0, top = 0, all_l = 0, all = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const double v = volume(p, i);
    const bool large = p.species[i] == kLarge;
    all += v;
    all_l += large ? v : 0;
    if (s.depth(p.position(i)) - p.radius[i] < layer) {  // its top reaches the layer
      top += v;
      top_l += large ? v : 0;
    }
  }
  if (top == 0 || all_l == 0) return NAN;
  return (top_l / top) / (all_l / all);
}

bool flow_slumps(const std::vector<double>& u) {
  double sum = 0;
  std::size_t n = 0;
  for (double v : u)
    if (std::isfinite(v)) sum += v, ++n;
  if (n == 0) return false;
  const double mean = sum / static_cast<double>(n);
  std::size_t low = 0;
  for (double v : u) low += std::isfinite(v) && v < 0.2 * mean ? 1 : 0;
  return low > n / 10;
}

double core_segregation(const Particles& p) {
  double v_all = 0, y_c = 0, z_c = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const double v = volume(p, i);
    v_all += v;
    y_c += v * p.y[i];
    z_c += v * p.z[i];
  }
  if (v_all == 0) return NAN;
  y_c /= v_all;
  z_c /= v_all;
  double d[2] = {0, 0}, w[2] = {0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const int k = p.species[i] == kLarge ? 1 : 0;
    const double v = volume(p, i);
    d[k] += v * std::hypot(p.y[i] - y_c, p.z[i] - z_c);
    w[k] += v;
  }
  if (w[0] == 0 || w[1] == 0) return NAN;
  return (d[1] / w[1] - d[0] / w[0]) / ((d[0] + d[1]) / (w[0] + w[1]));
}

namespace {
double corotation(const Particles& p, const FreeSurface& s, double R, double layer, double omega,
                  bool near_wall_only) {
  if (!s.valid) return NAN;
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!flowing(p, i)) continue;
    const double rr = std::hypot(p.y[i], p.z[i]);
    if (rr < 0.3 * R || s.depth(p.position(i)) < 2 * layer) continue;
    if (near_wall_only && norm(p.position(i)) < R - layer) continue;
    // Angular velocity about +x: (r × v)_x / r_perp².
    sum += (p.y[i] * p.vz[i] - p.z[i] * p.vy[i]) / (rr * rr);
    ++n;
  }
  return n ? sum / n / omega : NAN;
}
}  // namespace

double wall_corotation(const Particles& p, const FreeSurface& s, double R, double layer, double omega) {
  return corotation(p, s, R, layer, omega, true);
}
double bed_corotation(const Particles& p, const FreeSurface& s, double R, double layer, double omega) {
  return corotation(p, s, R, layer, omega, false);
}

}  // namespace dem
