// The reduced model's blind prediction from one drift window of a DEM run file (/drift_early,
// /drift_late, or /drift), with the settings of docs/agreement-settings.toml, and its comparison
// with the DEM's own result (docs/agreement.md).
#pragma once

#include <string>
#include <vector>

#include "pipeline/agreement_settings.hpp"
#include "pipeline/dem_result.hpp"
#include "reduced/prediction.hpp"
#include "reduced/state_drift.hpp"
#include "reduced/uncertainty.hpp"

namespace pipeline {

struct WindowPrediction {
  std::string group, label;      // "drift_early", "early (entries 2-6 s)"
  double from = 0, to = 0, passes = 0;
  std::vector<double> x, mean_small, mean_large, se_small, se_large, n_small, n_large;
  double se_small_median = NAN, se_large_median = NAN;
  bool ok = false;               // a prediction was made
  std::string error;             // why not (missing table, too few rows, solver failure)
  reduced::Prediction prediction;
  // The prediction's spread over the drift table resampled within its sampling error
  // (samples = 0 when not computed; spread_error says why).
  reduced::PredictionSpread spread;
  std::string spread_error;
};

WindowPrediction predict_window(const DemResult& dem, const std::string& group,
                                const AgreementSettings& s);

// A finished run whose whole-run /drift_state lends its departures by composition to other runs
// of the same bed (docs/agreement.md, "Drift by state: the model and its test").
struct StateSource {
  DemResult dem;
  reduced::StateDriftTable table;
};
StateSource read_state_source(const std::string& run_file, const AgreementSettings& s);
// Whether `source` may lend to `dem`: another run, of the same radius and requested fill; else why not.
std::string borrowing_refused(const DemResult& dem, const StateSource& source);
// The early window's x-only table of `dem` plus the source's departures (blind: nothing of `dem`
// after the early window enters), from that window's prediction `early`. No resampling.
WindowPrediction predict_borrowed(const DemResult& dem, const WindowPrediction& early, const StateSource& source,
                                  const AgreementSettings& s);

struct Comparison {
  bool available = false;        // DEM settled and a prediction exists
  bool pattern_agrees = false;
  // I_pred - I_inf(DEM); its error combines the DEM's I_inf error and the prediction's spread
  double d_index = NAN, d_index_error = NAN;
  double half_time_ratio = NAN, half_time_ratio_error = NAN;  // t_half(pred) / t_half(DEM)
};
Comparison compare(const DemResult& dem, const WindowPrediction& w);

// The criteria of docs/agreement.md ("Criteria that can fail") applied to one comparison.
struct Verdict {
  bool available = false;                        // as Comparison::available
  double d_index_tolerance = NAN;                // max(di_floor, di_share |I_inf(DEM)|)
  bool pattern = false, d_index = false, ratio = false;
  bool agrees() const { return available && pattern && d_index && ratio; }
};
Verdict judge(const DemResult& dem, const Comparison& c, const AgreementSettings& s);

}  // namespace pipeline
