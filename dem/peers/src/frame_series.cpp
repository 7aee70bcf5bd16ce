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

void summarise_series(RunSummary& r, const Columns& s, const Case& c) {
  const auto& t = s.at("time");
  r.simulated = t.empty() ? 0 : t.back();
  const double t_flow = 0.25 * 60.0 / c.rpm;  // after the start-up of the flow
  auto mean_after = [&](const std::string& name) {
    double acc = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t_flow && std::isfinite(s.at(name)[k])) acc += s.at(name)[k], ++n;
    return n ? acc / n : NAN;
  };
  r.angle_of_repose = mean_after("angle_of_repose_deg");
  r.flowing_layer = mean_after("flowing_layer_m");
  r.surface_speed = mean_after("surface_speed_m_s");
  r.corotation = mean_after("wall_corotation");
  r.bed_corotation = mean_after("bed_corotation");
  r.slipping = bed_slips(r.corotation);
  std::vector<double> u_flow;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_flow) u_flow.push_back(s.at("surface_speed_m_s")[k]);
  r.slumping = flow_slumps(u_flow);
  r.energy_residual_max = NAN;
  for (double v : s.at("max_overlap")) r.max_overlap = std::max(r.max_overlap, v);
  const auto& rs = s.at("core_segregation");
  r.radially_segregated = !rs.empty() && rs.back() > kRadialThreshold;
  r.settled = settled_test(t, s.at("segregation_index"), kSettledWindow);
  for (std::size_t k = 1, n = t.size(); n > 0 && k <= 8; ++k) {
    const std::size_t at = k * n / 8 - (k * n / 8 > 0 ? 1 : 0);
    if (r.index_so_far.empty() || r.index_so_far.back()[0] != t[at]) r.index_so_far.push_back({t[at], s.at("segregation_index")[at]});
  }
  if (!r.settled.settled) r.pattern = "transient";
  else if (r.settled.i_inf > kPatternThreshold) r.pattern = "LSL";
  else if (r.settled.i_inf < -kPatternThreshold) r.pattern = "SLS";
  else r.pattern = "none";
}

Attributes result_attributes(const RunSummary& r) {
  return {{"I_inf", r.settled.i_inf}, {"I_inf_error", r.settled.i_inf_error}, {"I_fluctuation", r.settled.fluctuation},
          {"settled", std::int64_t(r.settled.settled)}, {"pattern", r.pattern},
          {"angle_of_repose_deg", r.angle_of_repose}, {"flowing_layer_m", r.flowing_layer},
          {"surface_speed_m_s", r.surface_speed}, {"wall_corotation", r.corotation},
          {"bed_corotation", r.bed_corotation}, {"slipping", std::int64_t(r.slipping)},
          {"slumping", std::int64_t(r.slumping)}, {"energy_residual_max", r.energy_residual_max}};
}

Columns drift_columns(const DriftColumns& d) {
  return {{"x_m", d.x_m}, {"mean_dx_small_m", d.mean_dx_small_m}, {"mean_dx_large_m", d.mean_dx_large_m},
          {"var_dx_small_m2", d.var_dx_small_m2}, {"var_dx_large_m2", d.var_dx_large_m2},
          {"pass_period_s", d.pass_period_s}, {"pass_period_small_s", d.pass_period_small_s},
          {"pass_period_large_s", d.pass_period_large_s}, {"n_small", d.n_small}, {"n_large", d.n_large},
          {"se_dx_small_m", d.se_dx_small_m}, {"se_dx_large_m", d.se_dx_large_m}};
}

}  // namespace dem
