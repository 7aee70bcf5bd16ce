#include "pipeline/dem_result.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dem/io/run_file.hpp"

namespace pipeline {

double dem_half_time(const std::vector<double>& t, const std::vector<double>& I, double i_inf,
                     double smoothing) {
  if (t.size() != I.size() || t.empty() || i_inf == 0 || !std::isfinite(i_inf)) return NAN;
  const double target = 0.5 * i_inf;
  double sum = 0;
  std::size_t lo = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    sum += I[k];
    while (t[k] - t[lo] > smoothing) sum -= I[lo++];
    const double mean = sum / static_cast<double>(k - lo + 1);
    if (t[k] - t.front() < smoothing) continue;  // a full window first
    if ((i_inf > 0 && mean >= target) || (i_inf < 0 && mean <= target)) return t[k];
  }
  return NAN;
}

double mean_radial(const DemResult& d, double from, double to) {
  double s = 0, n = 0;
  for (std::size_t k = 0; k < d.radial.size() && k < d.t.size(); ++k)
    if (d.t[k] >= from && d.t[k] < to && std::isfinite(d.radial[k])) s += d.radial[k], n += 1;
  return n > 0 ? s / n : NAN;
}

DemResult read_dem_result(const std::string& run_file, const AgreementSettings& s) {
  DemResult r;
  r.run_file = run_file;
  if (!dem::has_attribute(run_file, "complete") || dem::read_attribute_int(run_file, "complete") != 1)
    throw std::runtime_error(run_file + ": the run is not complete (complete != 1)");
  const std::string case_toml = dem::read_attribute_string(run_file, "case_toml");
  r.c = dem::parse_case(case_toml, run_file + ":case_toml");
  r.wall_lattice = wall_lattice_of(case_toml, r.c);
  r.fill_achieved = dem::read_attribute_double(run_file, "achieved_fill");
  r.t = dem::read_series(run_file, "time");
  r.index = dem::read_series(run_file, "segregation_index");
  if (r.t.size() != r.index.size() || r.t.empty())
    throw std::runtime_error(run_file + ": /series/time and /series/segregation_index differ in length or are empty");
  try {
    r.radial = dem::read_series(run_file, "core_segregation");
  } catch (const std::exception&) {
    r.radial.clear();
  }
  const double duration = r.t.back();
  r.settled = dem::settled_test(r.t, r.index, s.settled_window_s);
  if (!r.settled.settled) r.pattern = "not settled";
  else if (r.settled.i_inf > s.pattern_threshold) r.pattern = "LSL";
  else if (r.settled.i_inf < -s.pattern_threshold) r.pattern = "SLS";
  else r.pattern = "none";
  // Trend: slope of I over the settled window.
  double st = 0, si = 0, stt = 0, sti = 0, n = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= duration - r.settled.window && std::isfinite(r.index[k])) {
      st += r.t[k], si += r.index[k], stt += r.t[k] * r.t[k], sti += r.t[k] * r.index[k], n += 1;
    }
  r.trend_per_100s = n > 2 ? 100.0 * (n * sti - st * si) / (n * stt - st * st) : NAN;
  r.t_half = r.settled.settled ? dem_half_time(r.t, r.index, r.settled.i_inf, s.t_half_smoothing_s) : NAN;
  return r;
}

std::string wall_lattice_of(const std::string& case_toml, const dem::Case& c) {
  if (c.wall != dem::WallKind::rough) return "";
  if (case_toml.find("wall_lattice") == std::string::npos) return "fibonacci";
  return c.wall_lattice == dem::RoughLattice::fibonacci ? "fibonacci" : "rings";
}

}  // namespace pipeline
