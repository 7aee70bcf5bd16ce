#include "reduced/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "reduced/transport.hpp"

namespace reduced {

namespace {
// One species' columns resampled in place (counts n per row).
void resample_species(std::vector<double>& mean, std::vector<double>& var, const std::vector<double>& n,
                      const char* species, std::mt19937_64& rng) {
  std::normal_distribution<double> z(0.0, 1.0);
  for (std::size_t k = 0; k < mean.size(); ++k) {
    if (!(n[k] >= 2.0))
      throw std::invalid_argument(std::string("n_") + species + " row " + std::to_string(k + 1) + " = " +
                                  std::to_string(n[k]) + ": the uncertainty needs >= 2 passes per row");
    const double v = var[k];
    mean[k] += std::sqrt(v / n[k]) * z(rng);
    var[k] = std::max(0.0, v + v * std::sqrt(2.0 / (n[k] - 1.0)) * z(rng));
  }
}

double sd(const std::vector<double>& v, double mean) {
  double s = 0;
  for (double a : v) s += (a - mean) * (a - mean);
  return v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0.0;
}
double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double a : v) s += a;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}
}  // namespace

DriftTable resample(const DriftTable& table, std::mt19937_64& rng) {
  const std::size_t rows = table.x_m.size();
  if (table.n_small.size() != rows || table.n_large.size() != rows)
    throw std::invalid_argument(table.origin + ": the drift table has no pass counts (n_small, n_large), "
                                "so its sampling error is unknown");
  DriftTable r = table;
  resample_species(r.mean_dx_small_m, r.var_dx_small_m2, r.n_small, "small", rng);
  resample_species(r.mean_dx_large_m, r.var_dx_large_m2, r.n_large, "large", rng);
  return r;
}

PredictionSpread predict_spread(const Bed& bed, const DriftTable& table, double large_fraction,
                                const PredictionSettings& settings, int samples, std::uint64_t seed) {
  if (samples < 2)
    throw std::invalid_argument("uncertainty samples = " + std::to_string(samples) + " is out of range: must be >= 2");
  std::mt19937_64 rng(seed);
  PredictionSpread s;
  std::vector<double> index, t_half;
  for (int k = 0; k < samples; ++k) {
    const DriftTable t = resample(table, rng);  // drawn before trying, so one failure shifts no other draw
    try {
      validate(t);
      const Prediction p = predict(bed, transport_from_passes(interpolated_passes(t)), large_fraction, settings);
      index.push_back(p.index_final);
      t_half.push_back(p.t_half);
      switch (p.pattern) {
        case Pattern::SLS: ++s.sls; break;
        case Pattern::LSL: ++s.lsl; break;
        case Pattern::none: ++s.none; break;
        case Pattern::multi_band: ++s.other; break;
      }
    } catch (const std::exception&) {
      ++s.failed;
    }
  }
  s.samples = static_cast<int>(index.size());
  s.index_mean = mean_of(index);
  s.index_sd = sd(index, s.index_mean);
  s.t_half_mean = mean_of(t_half);
  s.t_half_sd = sd(t_half, s.t_half_mean);
  return s;
}

}  // namespace reduced
