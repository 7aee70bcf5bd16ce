// What a finished DEM run file says about segregation (for the pipeline and the agreement study):
// the case, I(t), the settled test (docs/tumbler-scene.md) recomputed from the series, the trend
// of I over the last window, and the DEM's half time.
#pragma once

#include <string>
#include <vector>

#include "pipeline/agreement_settings.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/tumbler/run.hpp"

namespace pipeline {

struct DemResult {
  std::string run_file;
  dem::Case c;
  double fill_achieved = 0;
  std::vector<double> t, index, radial;  // radial: /series/core_segregation (empty if absent)
  dem::SettledTest settled;
  std::string pattern;          // "SLS", "LSL", "none", or "not settled"
  double trend_per_100s = 0;    // least-squares slope of I over the settled window [1/(100 s)]
  double t_half = 0;            // NaN unless settled and I_inf != 0
  std::string wall_lattice;     // "rings", "fibonacci" or "" (smooth): wall_lattice_of
  double large_share() const { return c.large.volume_share; }
};

// The rough wall's lattice a run used: the case's key, or "fibonacci" for a run file whose case
// predates the key (tumbler.wall_lattice came with the ring lattice; every rough wall before it
// was the Fibonacci one, while the parser's default for a missing key is now rings); "" for a
// smooth wall.
std::string wall_lattice_of(const std::string& case_toml, const dem::Case& c);

// Reads a complete run file (throws naming the file if it is partial or lacks the series).
DemResult read_dem_result(const std::string& run_file, const AgreementSettings& s);

// Mean of the radial segregation measure over samples with from <= t < to (NaN if none).
double mean_radial(const DemResult& d, double from, double to);

// First time the trailing running mean of I over `smoothing` seconds reaches i_inf/2 (same sign);
// NaN if never or if i_inf == 0.
double dem_half_time(const std::vector<double>& t, const std::vector<double>& index, double i_inf,
                     double smoothing);

}  // namespace pipeline
