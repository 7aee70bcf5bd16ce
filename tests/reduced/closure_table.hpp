// Test fixture: a drift table sampled from the closure (reduced/closure.hpp), as a DEM run would
// measure it if the closure were the truth.
#pragma once

#include "reduced/closure.hpp"
#include "reduced/drift_table.hpp"

// `rows` rows evenly over `fraction` of the bed's active extent; with passes > 0, that many
// passes of each species per row (the counts the uncertainty needs), else no counts.
inline reduced::DriftTable closure_table(const reduced::Bed& bed, int rows, double fraction, double passes = 0.0) {
  reduced::DriftTable t;
  t.origin = "closure";
  const reduced::ClosureParameters cp;
  for (int k = 0; k < rows; ++k) {
    const double x = bed.x_end * (-1.0 + 2.0 * k / (rows - 1)) * fraction;
    const reduced::PassStatistics s = reduced::closure_passes(bed, cp, x);
    t.x_m.push_back(x);
    t.mean_dx_small_m.push_back(s.mean_small);
    t.mean_dx_large_m.push_back(s.mean_large);
    t.var_dx_small_m2.push_back(s.var_small);
    t.var_dx_large_m2.push_back(s.var_large);
    t.pass_period_small_s.push_back(s.period_small);
    t.pass_period_large_s.push_back(s.period_large);
    if (passes > 0.0) {
      t.n_small.push_back(passes);
      t.n_large.push_back(passes);
    }
  }
  return t;
}
