#include "dem/peers/frame_series.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "dem/analysis/analysis.hpp"
#include "dem/engine/cell_list.hpp"
#include "dem/engine/species.hpp"

namespace dem {

std::uint64_t SampleSteps::next_due(std::uint64_t k) const {
  std::uint64_t next = UINT64_MAX;
  for (const std::uint64_t e : {series, drift, profile, snapshot}) next = std::min(next, (k / e + 1) * e);
  return next;
}

std::uint64_t SampleSteps::stride() const {
  return std::gcd(std::gcd(series, drift), std::gcd(profile, snapshot));
}

SampleSteps sample_steps(const Case& c) {
  const auto every = [&](double seconds) { return std::max<std::uint64_t>(1, std::llround(seconds / c.dt())); };
  return {every(c.series_interval), every(kDriftObservationSeconds), every(c.profile_interval), every(c.snapshot_interval)};
}

double kinetic_plus_potential(const Particles& p) {
  double e = p.kinetic_energy();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed(i)) e += p.mass[i] * 9.81 * p.z[i];
  return e;
}

double largest_overlap(const Particles& p, const Case& c) {
  double rmax = 0, worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) rmax = std::max(rmax, p.radius[i]);
  if (!(rmax > 0)) return 0;
  const double w = 2 * rmax;
  const auto cell = [&](double v) { return static_cast<long>(std::floor(v / w)); };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < p.size(); ++i) cells[sparse_cell_key(cell(p.x[i]), cell(p.y[i]), cell(p.z[i]))].push_back(i);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (c.wall == WallKind::smooth)
      worst = std::max(worst, (norm(p.position(i)) + p.radius[i] - c.radius) / (2 * p.radius[i]));  // as the engine's
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long d = -1; d <= 1; ++d) {
          const auto it = cells.find(sparse_cell_key(cell(p.x[i]) + a, cell(p.y[i]) + b, cell(p.z[i]) + d));
          if (it == cells.end()) continue;
          for (const std::size_t j : it->second)
            if (j > i) {
              const double sum = p.radius[i] + p.radius[j];
              worst = std::max(worst, (sum - norm(p.position(i) - p.position(j))) / sum);
            }
        }
  }
  return worst;
}

void sample_series(Columns& s, double t, const Particles& p, const Case& c, double energy0) {
  const double dl = c.large.diameter;
  const double outer = c.radius + (c.wall == WallKind::rough ? c.wall_particle_diameter : 0.0);
  std::size_t outside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) outside += !p.fixed(i) && norm(p.position(i)) > outer;
  const FreeSurface fs = fit_free_surface(p, c.radius);
  s["time"].push_back(t);
  s["segregation_index"].push_back(segregation_index(p, c.radius));
  s["angle_of_repose_deg"].push_back(fs.valid ? fs.angle_deg : NAN);
  s["flowing_layer_m"].push_back(flowing_layer_thickness(p, fs, 0.5 * dl));
  s["surface_speed_m_s"].push_back(surface_velocity(p, fs, dl));
  s["radial_segregation"].push_back(radial_segregation(p, fs, 0.5 * c.small.diameter));
  s["core_segregation"].push_back(core_segregation(p));
  s["wall_corotation"].push_back(wall_corotation(p, fs, c.radius, dl, c.omega()));
  s["bed_corotation"].push_back(bed_corotation(p, fs, c.radius, dl, c.omega()));
  s["max_overlap"].push_back(largest_overlap(p, c));
  s["outside"].push_back(static_cast<double>(outside));
  s["wall_work_J"].push_back(NAN);  // the engine's ledger; LAMMPS's frames do not carry it
  s["dissipation_J"].push_back(NAN);
  s["mechanical_energy_change_J"].push_back(kinetic_plus_potential(p) - energy0);
  s["energy_residual"].push_back(NAN);
}

}  // namespace dem
