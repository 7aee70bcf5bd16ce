// The drift–curvature closure (paper §III C) and the pattern classification.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reduced/closure.hpp"
#include "reduced/pattern.hpp"
#include "reduced/prediction.hpp"

using namespace reduced;

TEST(Closure, PassStatisticsFollowTheTrajectoryModel) {
  const Bed bed = make_bed(0.07, 0.3);
  ClosureParameters p;
  p.curvature = 0.1, p.surface_drift = 0.03, p.deep_drift = -0.01, p.small_exit = 0.4;
  const double x = 0.02, shape = x * surface_half_chord(bed, x) / bed.x_end;
  const PassStatistics s = closure_passes(bed, p, x);
  EXPECT_NEAR(s.mean_large, 0.03 * shape, 1e-18);  // X(1) − x = d_L
  EXPECT_NEAR(s.mean_small, 0.1 * shape * std::sin(0.4 * std::numbers::pi) - 0.01 * shape * 0.4,
              1e-18);
  EXPECT_NEAR(s.period_small, rotation_pass_period(bed, x, p.omega), 1e-15);
  EXPECT_NEAR(closure_passes(bed, p, -x).mean_small, -s.mean_small, 1e-18);  // odd in x
}

TEST(Closure, CurvatureGivesSlsAndSurfaceDriftGivesLsl) {
  const Bed bed = make_bed(0.07, 0.3);
  PredictionSettings fast;
  fast.cells = 80;
  fast.keep_profiles = false;
  ClosureParameters curved;
  curved.curvature = 0.2, curved.surface_drift = 0.0, curved.deep_drift = 0.0;
  const Prediction sls = predict(bed, closure_transport(bed, curved), 0.5, fast);
  EXPECT_EQ(sls.pattern, Pattern::SLS);
  ClosureParameters drifting;
  drifting.curvature = 0.0, drifting.surface_drift = 0.05, drifting.deep_drift = -0.05;
  const Prediction lsl = predict(bed, closure_transport(bed, drifting), 0.5, fast);
  EXPECT_EQ(lsl.pattern, Pattern::LSL);
  EXPECT_NEAR(lsl.index_final, lsl.index_steady_analytic, 1e-3);
  EXPECT_GT(lsl.t_half, 0.0);
}

TEST(Closure, BadParametersNameTheKey) {
  ClosureParameters p;
  p.small_exit = 1.5;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("small-exit = 1.5"), std::string::npos);
  }
}

TEST(Pattern, CountsBandsAndClassifies) {
  const std::vector<double> lsl = {0.9, 0.9, 0.5, 0.1, 0.1, 0.52, 0.95};
  EXPECT_EQ(count_bands(lsl, 0.5), 3);
  EXPECT_EQ(classify(0.3, 3), Pattern::LSL);
  EXPECT_EQ(classify(-0.3, 3), Pattern::SLS);
  EXPECT_EQ(classify(0.01, 3), Pattern::none);
  EXPECT_EQ(classify(0.01, 5), Pattern::multi_band);
  EXPECT_EQ(count_bands({0.1, 0.9, 0.1, 0.9, 0.1}, 0.5), 5);
  EXPECT_EQ(count_bands({0.5, 0.55, 0.45}, 0.5), 0);
}

// Unequal per-pass spreads switch on the Kramers–Moyal drift, singular like 1/A at the chord ends:
// the analytic steady state is then refused, visibly, while the transient still conserves volume.
TEST(Closure, UnequalSpreadsKeepTheTransientAndReportTheMissingSteadyState) {
  const Bed bed = make_bed(0.07, 0.3);
  ClosureParameters p;
  p.sigma_large = 4e-3;
  const Transport t = closure_transport(bed, p);
  EXPECT_TRUE(t.kramers_moyal);
  PredictionSettings fast;
  fast.cells = 80;
  fast.keep_profiles = false;
  const Prediction r = predict(bed, t, 0.5, fast);
  EXPECT_TRUE(std::isfinite(r.index_final));
  EXPECT_LT(r.transient.max_volume_error, 1e-10);
  EXPECT_TRUE(std::isnan(r.index_steady_analytic));
  EXPECT_FALSE(r.steady_analytic_failure.empty());
}
