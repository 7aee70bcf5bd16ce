// The analytic steady state: closed forms against the independent ODE quadrature, the volume
// constraint, and the discrete steady state converging to it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reduced/gsl_util.hpp"
#include "reduced/steady_state.hpp"

using namespace reduced;

namespace {
Transport sine(const Bed& bed, double peclet, double ratio) {
  const double d = 1e-6, v = peclet * d / bed.x_end, xe = bed.x_end;
  Transport t;
  t.drift = [=](double x) { return v * std::sin(std::numbers::pi * x / xe); };
  t.diffusivity_small = [=](double) { return d; };
  t.diffusivity_large = [=](double) { return ratio * d; };
  return t;
}
}  // namespace

TEST(SteadyState, CommonDiffusionIsLogisticOfPotential) {
  const Bed bed = make_bed(0.07, 0.3);
  const AnalyticSteadyState s(bed, sine(bed, 8.0, 1.0), 0.5);
  ASSERT_EQ(s.form(), DiffusionForm::common);
  // logit c(x) − logit c(0) = Ψ(x) = (Pe/π)(1 − cos(πx/x_e)).
  const double xe = bed.x_end, pe = 8.0;
  auto logit = [](double c) { return std::log(c / (1 - c)); };
  for (double xi : {-0.8, -0.3, 0.2, 0.6, 0.95}) {
    const double psi = pe / std::numbers::pi * (1 - std::cos(std::numbers::pi * xi));
    EXPECT_NEAR(logit(s.concentration(xi * xe)) - logit(s.concentration(0.0)), psi, 1e-9);
  }
}

TEST(SteadyState, VolumeConstraintHolds) {
  for (double fill : {0.1, 0.5, 0.7}) {
    const Bed bed = make_bed(0.07, fill);
    const AnalyticSteadyState s(bed, sine(bed, 5.0, 1.0), 0.35);
    const double vl = gsl::integrate(
        [&](double x) { return active_area(bed, x) * s.concentration(x); }, -bed.x_end, bed.x_end,
        1e-14, 1e-10);
    EXPECT_NEAR(vl / active_volume(bed), 0.35, 1e-7) << "fill " << fill;
  }
}

TEST(SteadyState, ClosedFormsAgreeWithOdeQuadrature) {
  const Bed bed = make_bed(0.07, 0.4);
  for (double ratio : {1.0, 2.5, 0.4}) {
    const Transport t = sine(bed, 6.0, ratio);
    const AnalyticSteadyState closed(bed, t, 0.45, 4096);
    const AnalyticSteadyState ode(bed, t, 0.45, 4096, true);
    EXPECT_EQ(closed.form(), ratio == 1.0 ? DiffusionForm::common : DiffusionForm::proportional);
    EXPECT_EQ(ode.form(), DiffusionForm::general);
    EXPECT_NEAR(closed.index(), ode.index(), 1e-9) << ratio;
    for (double xi : {-0.9, -0.1, 0.5})
      EXPECT_NEAR(closed.concentration(xi * bed.x_end), ode.concentration(xi * bed.x_end), 1e-8);
  }
}

TEST(SteadyState, DiscreteSteadyStateConvergesAtSecondOrder) {
  const Bed bed = make_bed(0.07, 0.3);
  const Transport t = sine(bed, 10.0, 1.0);
  const AnalyticSteadyState exact(bed, t, 0.5, 8192);
  double previous = 0.0;
  for (int n : {40, 80, 160}) {
    const auto c = discrete_steady_state(bed, t, n, 0.5);
    const auto ref = exact.on_grid(make_grid(bed, n));
    double e = 0.0;
    for (int i = 0; i < n; ++i) e = std::max(e, std::fabs(c[i] - ref[i]));
    if (previous > 0.0) {
      EXPECT_NEAR(std::log2(previous / e), 2.0, 0.1) << n;
    }
    previous = e;
  }
}

TEST(SteadyState, RejectsVanishingDiffusion) {
  const Bed bed = make_bed(0.07, 0.3);
  EXPECT_THROW(AnalyticSteadyState(bed, sine(bed, 1.0, 0.0), 0.5), std::invalid_argument);
}
