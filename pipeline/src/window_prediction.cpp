#include "pipeline/window_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "dem/io/run_file.hpp"
#include "reduced/drift_table.hpp"
#include "reduced/pattern.hpp"
#include "reduced/state_drift.hpp"

namespace pipeline {

namespace {
double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double a) { return !std::isfinite(a); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
// The bed a prediction uses: the run's radius and its achieved or requested fill ([reduced] fill).
reduced::Bed bed_of(const DemResult& dem, const AgreementSettings& s) {
  return reduced::make_bed(dem.c.radius, s.achieved_fill ? dem.fill_achieved : dem.c.fill);
}

reduced::PredictionSettings prediction_settings(const AgreementSettings& s) {
  reduced::PredictionSettings ps;
  ps.cells = s.cells;
  ps.rel_tol = s.rel_tol;
  ps.abs_tol = s.abs_tol;
  return ps;
}
}  // namespace

WindowPrediction predict_window(const DemResult& dem, const std::string& group, const AgreementSettings& s) {
  WindowPrediction w;
  w.group = group;
  const std::string& f = dem.run_file;
  if (dem::has_attribute(f, group + "_from_s")) {
    w.from = dem::read_attribute_double(f, group + "_from_s");
    w.to = dem::read_attribute_double(f, group + "_to_s");
    w.passes = dem::read_attribute_double(f, group + "_passes");
  }
  char label[96];
  const bool by_state = group == "drift_state";
  if (group == "drift") std::snprintf(label, sizeof label, "whole run");
  else if (by_state) std::snprintf(label, sizeof label, "by state (whole run)");
  else if (std::isinf(w.to)) std::snprintf(label, sizeof label, "%s (entries t >= %.3g s)", group == "drift_late" ? "late" : group.c_str(), w.from);
  else std::snprintf(label, sizeof label, "%s (entries %.3g-%.3g s)", group == "drift_early" ? "early" : group.c_str(), w.from, w.to);
  w.label = label;
  try {
    w.x = dem::read_dataset(f, "/" + group + "/x_m");
    w.mean_small = dem::read_dataset(f, "/" + group + "/mean_dx_small_m");
    w.mean_large = dem::read_dataset(f, "/" + group + "/mean_dx_large_m");
    w.se_small = dem::read_dataset(f, "/" + group + "/se_dx_small_m");
    w.se_large = dem::read_dataset(f, "/" + group + "/se_dx_large_m");
    w.n_small = dem::read_dataset(f, "/" + group + "/n_small");
    w.n_large = dem::read_dataset(f, "/" + group + "/n_large");
    if (w.x.empty()) throw std::runtime_error("the table has no rows");  // written empty: no bin qualified
  } catch (const std::exception& e) {
    w.error = "no /" + group + " table" +
              (by_state ? (dem::has_attribute(f, "drift_state") ? " (" + dem::read_attribute_string(f, "drift_state") + ")"
                                                                 : " (run predates the drift by state)")
               : dem::has_attribute(f, "drift_windows") ? " (" + dem::read_attribute_string(f, "drift_windows") + ")"
               : group != "drift" && !dem::has_attribute(f, group + "_from_s") ? " (run predates the drift windows)"
               : group != "drift" ? " (" + std::to_string(static_cast<long long>(w.passes)) +
                                        " passes entered; no bin with 5 of each species)"
                                  : std::string(" (") + e.what() + ")");
    return w;
  }
  w.se_small_median = median(w.se_small);
  w.se_large_median = median(w.se_large);
  try {
    const reduced::Bed bed = bed_of(dem, s);
    // By state: the model of docs/reduced-model.md §13 with its default rows; the pooled table
    // stands for the x-only checks. The resampling is for x-only tables.
    const std::optional<reduced::StateDriftTable> states =
        by_state ? std::optional(reduced::read_state_drift_hdf5(f, group)) : std::nullopt;
    const reduced::DriftTable table = states ? reduced::pooled(*states) : reduced::read_drift_table(f, group);
    reduced::check_fits(table, bed);
    if (states) reduced::check_fits(*states, bed);
    const reduced::Transport tr = states ? reduced::transport_from_state_table(*states)
                                         : reduced::transport_from_passes(reduced::interpolated_passes(table));
    const reduced::PredictionSettings ps = prediction_settings(s);
    w.prediction = reduced::predict(bed, tr, dem.large_share(), ps);
    w.ok = true;
    if (states) {
      w.spread_error = "no resampling for drift by state";
      return w;
    }
    try {
      w.spread = reduced::predict_spread(bed, table, dem.large_share(), ps, s.uncertainty_samples,
                                         static_cast<std::uint64_t>(s.uncertainty_seed));
    } catch (const std::exception& e) {
      w.spread_error = e.what();
    }
  } catch (const std::exception& e) {
    w.error = std::string("reduced prediction failed: ") + e.what();
  }
  return w;
}

StateSource read_state_source(const std::string& run_file, const AgreementSettings& s) {
  StateSource src;
  src.dem = read_dem_result(run_file, s);
  src.table = reduced::read_state_drift_hdf5(run_file, "drift_state");
  return src;
}

std::string borrowing_refused(const DemResult& dem, const StateSource& source) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::equivalent(dem.run_file, source.dem.run_file, ec)) return "the source itself";
  if (dem.c.radius != source.dem.c.radius || dem.c.fill != source.dem.c.fill) {
    char b[160];
    std::snprintf(b, sizeof b, "another bed than the source's (R = %.3g m, fill %.2f against %.3g m, %.2f)",
                  dem.c.radius, dem.c.fill, source.dem.c.radius, source.dem.c.fill);
    return b;
  }
  return "";
}

WindowPrediction predict_borrowed(const DemResult& dem, const WindowPrediction& early, const StateSource& source,
                                  const AgreementSettings& s) {
  WindowPrediction w = early;
  w.label = "early + state of " + std::filesystem::path(source.dem.run_file).stem().string();
  w.spread = {};
  w.spread_error = "no resampling for drift by state";
  if (!w.ok) return w;
  w.ok = false;
  try {
    const reduced::Bed bed = bed_of(dem, s);
    const reduced::DriftTable table = reduced::read_drift_table(dem.run_file, "drift_early");
    reduced::check_fits(source.table, bed);
    const reduced::Transport tr = reduced::with_state_departures(
        reduced::transport_from_passes(reduced::interpolated_passes(table)), source.table);
    w.prediction = reduced::predict(bed, tr, dem.large_share(), prediction_settings(s));
    w.ok = true;
  } catch (const std::exception& e) {
    w.error = std::string("reduced prediction failed: ") + e.what();
  }
  return w;
}

Comparison compare(const DemResult& dem, const WindowPrediction& w) {
  Comparison c;
  if (!dem.settled.settled || !w.ok) return c;
  c.available = true;
  c.pattern_agrees = reduced::to_string(w.prediction.pattern) == dem.pattern;
  c.d_index = w.prediction.index_final - dem.settled.i_inf;
  const double pred_sd = w.spread.samples > 1 ? w.spread.index_sd : 0.0;
  c.d_index_error = std::hypot(dem.settled.i_inf_error, pred_sd);
  c.half_time_ratio = w.prediction.t_half / dem.t_half;
  // The DEM's t_half (first crossing of a running mean) carries no error estimate of its own.
  c.half_time_ratio_error = w.spread.samples > 1 ? c.half_time_ratio * w.spread.t_half_sd / w.prediction.t_half : NAN;
  return c;
}

Verdict judge(const DemResult& dem, const Comparison& c, const AgreementSettings& s) {
  Verdict v;
  if (!c.available) return v;
  v.available = true;
  v.d_index_tolerance = std::max(s.di_floor, s.di_share * std::fabs(dem.settled.i_inf));
  v.pattern = c.pattern_agrees;
  v.d_index = std::fabs(c.d_index) <= v.d_index_tolerance;
  v.ratio = c.half_time_ratio >= 1.0 / s.ratio_tolerance && c.half_time_ratio <= s.ratio_tolerance;
  return v;
}

}  // namespace pipeline
