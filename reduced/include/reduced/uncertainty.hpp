// The sampling error of a measured drift table carried into the prediction: a parametric
// bootstrap (docs/reduced-model.md, "Uncertainty from the measured drift"). Each resample draws,
// independently per row and species, the mean per-pass displacement from N(μ, σ²/n) and the
// variance from N(σ², σ⁴·2/(n − 1)) (the large-n sampling distribution of a variance, floored at
// 0); the pass periods are kept, their relative error being far below the drift's. The spread of
// I_inf, t_half and the pattern over the resamples is the prediction's uncertainty from the finite
// number of passes measured; it says nothing about the closure's own (model) error.
#pragma once

#include <cstdint>
#include <random>

#include "reduced/drift_table.hpp"
#include "reduced/geometry.hpp"
#include "reduced/prediction.hpp"

namespace reduced {

// Throws std::invalid_argument when the table has no counts (n_small, n_large) or a row with
// fewer than 2 passes of a species (its variance has no sampling error estimate).
DriftTable resample(const DriftTable& table, std::mt19937_64& rng);

struct PredictionSpread {
  int samples = 0;                          // predictions made (failed ones excluded)
  int failed = 0;                           // resamples the solver or validation refused
  double index_mean = 0, index_sd = 0;      // I_inf over the resamples
  double t_half_mean = 0, t_half_sd = 0;
  int sls = 0, lsl = 0, none = 0, other = 0;  // pattern counts
};

// `samples` resampled predictions (>= 2) with the random stream `seed`: the same inputs give the
// same spread. Runs the resamples in turn on the calling thread.
PredictionSpread predict_spread(const Bed& bed, const DriftTable& table, double large_fraction,
                                const PredictionSettings& settings, int samples, std::uint64_t seed);

}  // namespace reduced
