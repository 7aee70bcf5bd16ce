// A finished (or partly finished) sweep as a table: one row per combination of the axes, over its
// seeds: the DEM's I_inf ± SE and patterns, and beside them the reduced model's prediction from
// each finished run's early drift window (the blind one, docs/agreement.md) — the paper's Fig. 7
// and Fig. 14 drawn from our runs (`tumbler sweep collect`, docs/sweeps.md).
#pragma once

#include <string>
#include <vector>

#include "sweep/sweep_dir.hpp"

namespace sweep {

struct CollectedRow {
  std::vector<std::string> labels;   // one per axis
  std::vector<std::string> x_values; // each axis's first key's value (TOML), for plotting
  std::size_t seeds = 0, finished = 0, settled = 0;
  std::string dem_patterns;          // e.g. "SLS SLS" (one per finished seed; "transient" if unsettled)
  double dem_i_inf = 0, dem_i_err = 0;    // mean over finished seeds, standard error (NaN for one)
  std::string pred_patterns;
  double pred_i_inf = 0, pred_i_err = 0;  // the reduced model from each run's /drift_early
  std::string pred_error;                 // why a prediction could not be made, if one could not
};

std::vector<CollectedRow> collect(const SweepDir& d);
std::string collected_csv(const SweepDir& d, const std::vector<CollectedRow>& rows);
inline constexpr const char* kCollectedHeader = "# tumbler sweep collect";

}  // namespace sweep
