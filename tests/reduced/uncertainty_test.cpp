// The drift table's sampling error carried into the prediction (reduced/uncertainty.hpp): the
// resampled means and variances have the distribution stated there, every resample is a valid
// table, and the spread of I_inf shrinks as 1/√n with the number of passes per row.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "closure_table.hpp"
#include "reduced/uncertainty.hpp"

using namespace reduced;


TEST(Uncertainty, ResampledMomentsHaveTheStatedDistribution) {
  const Bed bed = make_bed(0.07, 0.3);
  const DriftTable t = closure_table(bed, 21, 0.98, 50.0);
  std::mt19937_64 rng(7);
  const int draws = 4000;
  const std::size_t row = 14;
  double sm = 0, sm2 = 0, sv = 0, sv2 = 0;
  for (int k = 0; k < draws; ++k) {
    const DriftTable r = resample(t, rng);
    const double dm = r.mean_dx_large_m[row] - t.mean_dx_large_m[row];
    const double dv = r.var_dx_small_m2[row] - t.var_dx_small_m2[row];
    sm += dm, sm2 += dm * dm, sv += dv, sv2 += dv * dv;
    EXPECT_EQ(r.x_m, t.x_m);
    EXPECT_EQ(r.pass_period_small_s, t.pass_period_small_s);
  }
  const double se_mean = std::sqrt(t.var_dx_large_m2[row] / 50.0);
  const double se_var = t.var_dx_small_m2[row] * std::sqrt(2.0 / 49.0);
  // Centred within 4 standard errors of the average; spread within 6 % (4 SEs of an SD estimate).
  EXPECT_NEAR(sm / draws, 0.0, 4.0 * se_mean / std::sqrt(draws));
  EXPECT_NEAR(std::sqrt(sm2 / draws) / se_mean, 1.0, 0.06);
  EXPECT_NEAR(sv / draws, 0.0, 4.0 * se_var / std::sqrt(draws));
  EXPECT_NEAR(std::sqrt(sv2 / draws) / se_var, 1.0, 0.06);
}

RC_GTEST_PROP(Uncertainty, EveryResampleIsAValidTable, ()) {
  const Bed bed = make_bed(0.07, 0.3);
  DriftTable t = closure_table(bed, 21, 0.98, 2.0 + *rc::gen::inRange(0, 500));
  // Variances down to zero and counts down to 2: the floor must keep every variance >= 0.
  const double scale = *rc::gen::inRange(0, 1001) / 1000.0;
  for (double& v : t.var_dx_small_m2) v *= scale;
  std::mt19937_64 rng(*rc::gen::inRange<std::uint64_t>(0, 1u << 30));
  const DriftTable r = resample(t, rng);
  validate(r);  // throws (fails the property) on a negative variance
  for (double v : r.var_dx_large_m2) RC_ASSERT(std::isfinite(v) && v >= 0.0);
}

TEST(Uncertainty, RefusesATableWithoutCounts) {
  const Bed bed = make_bed(0.07, 0.3);
  DriftTable t = closure_table(bed, 21, 0.98, 50.0);
  std::mt19937_64 rng(1);
  t.n_large.clear();
  EXPECT_THROW(resample(t, rng), std::invalid_argument);
  t = closure_table(bed, 21, 0.98, 1.0);
  try {
    resample(t, rng);
    FAIL() << "a row with one pass has no variance error and must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n_small row 1 = 1"), std::string::npos) << e.what();
  }
}

TEST(Uncertainty, SpreadOfTheIndexShrinksAsOneOverRootN) {
  const Bed bed = make_bed(0.07, 0.3);
  const int samples = 48;
  const PredictionSpread a = predict_spread(bed, closure_table(bed, 21, 0.98, 100.0), 0.5, {}, samples, 3);
  const PredictionSpread b = predict_spread(bed, closure_table(bed, 21, 0.98, 400.0), 0.5, {}, samples, 3);
  ASSERT_EQ(a.samples, samples);
  ASSERT_EQ(b.samples, samples);
  EXPECT_EQ(a.failed, 0);
  EXPECT_GT(a.index_sd, 0.0);
  // Four times the passes: half the spread. An SD from 48 draws is good to ~10 %, the ratio of
  // two to ~15 %: [1.5, 2.7] is about 3 SE each side.
  const double ratio = a.index_sd / b.index_sd;
  EXPECT_GT(ratio, 1.5) << a.index_sd << " vs " << b.index_sd;
  EXPECT_LT(ratio, 2.7) << a.index_sd << " vs " << b.index_sd;
  EXPECT_GT(a.t_half_sd, 0.0);
  // The closure's SLS is far from the pattern threshold: every resample keeps it.
  EXPECT_EQ(a.sls, samples);
  // Same inputs and seed, same spread.
  const PredictionSpread c = predict_spread(bed, closure_table(bed, 21, 0.98, 100.0), 0.5, {}, samples, 3);
  EXPECT_EQ(c.index_sd, a.index_sd);
}
