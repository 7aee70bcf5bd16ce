#include "dem/analysis/observables.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dem/analysis/analysis.hpp"

namespace dem {

TumblerObservables observe_tumbler(const Particles& p, const ObservableSettings& s) {
  TumblerObservables o;
  double m = 0, my = 0, mz = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed(i)) continue;
    o.ke_translational += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    o.ke_rotational += 0.5 * p.inertia(i) * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    m += p.mass[i];
    my += p.mass[i] * p.y[i];
    mz += p.mass[i] * p.z[i];
  }
  if (m > 0) o.centroid_angle_deg = std::atan2(my / m, -mz / m) * 180.0 / std::numbers::pi;
  const FreeSurface fs = fit_free_surface(p, s.radius);
  if (fs.valid) {
    o.angle_deg = fs.angle_deg;
    o.surface_velocity = surface_velocity(p, fs, s.large_diameter);
    o.flowing_layer = flowing_layer_thickness(p, fs, 0.5 * s.large_diameter);
  }
  return o;
}

const std::vector<ObservableInfo>& observable_list() {
  static const std::vector<ObservableInfo> list = {
      {"ke_translational_J", "J", &TumblerObservables::ke_translational},
      {"ke_rotational_J", "J", &TumblerObservables::ke_rotational},
      {"angle_of_repose_deg", "deg", &TumblerObservables::angle_deg},
      {"centroid_angle_deg", "deg", &TumblerObservables::centroid_angle_deg},
      {"surface_velocity_m_s", "m/s", &TumblerObservables::surface_velocity},
      {"flowing_layer_m", "m", &TumblerObservables::flowing_layer},
  };
  return list;
}

BlockMean block_mean(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1, int blocks) {
  if (t.size() != v.size()) throw std::invalid_argument("block_mean: t and v differ in length");
  if (blocks < 2) throw std::invalid_argument("block_mean: blocks = " + std::to_string(blocks) + ": must be >= 2");
  if (!(t1 > t0)) throw std::invalid_argument("block_mean: the window must have t1 > t0");
  BlockMean r;
  r.blocks = blocks;
  std::vector<double> sum(static_cast<std::size_t>(blocks), 0.0);
  std::vector<std::size_t> cnt(static_cast<std::size_t>(blocks), 0);
  const double len = (t1 - t0) / blocks;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] >= t1) continue;
    if (!std::isfinite(v[i])) {
      ++r.skipped;
      continue;
    }
    const auto b = static_cast<std::size_t>(std::min<double>(blocks - 1, std::floor((t[i] - t0) / len)));
    sum[b] += v[i];
    ++cnt[b];
    ++r.samples;
  }
  std::vector<double> means;
  for (std::size_t b = 0; b < sum.size(); ++b) {
    if (cnt[b] == 0) return r;  // invalid
    means.push_back(sum[b] / static_cast<double>(cnt[b]));
  }
  double s = 0;
  for (const double mb : means) s += mb;
  r.mean = s / blocks;
  double ss = 0;  // two passes: the spread is small beside the mean for the energies
  for (const double mb : means) ss += (mb - r.mean) * (mb - r.mean);
  const double var = ss / (blocks - 1);
  r.se = std::sqrt(var / blocks);
  r.valid = true;
  return r;
}

double difference_in_se(const BlockMean& a, const BlockMean& b) {
  if (!a.valid || !b.valid) return NAN;
  if (a.mean == b.mean) return 0.0;
  const double se = std::hypot(a.se, b.se);
  return se > 0 ? (a.mean - b.mean) / se : NAN;
}

}  // namespace dem
