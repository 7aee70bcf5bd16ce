// The Scharfetter–Gummel finite-volume scheme: Bernoulli identities, exact zero flux on the
// discrete logistic profile, invariance of [0, 1], conservation, analytic Jacobian; the random
// fields include drift that depends on the local composition (Transport::drift_states).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <numbers>

#include "reduced/discretisation.hpp"

using namespace reduced;

namespace {

// Random smooth fields: v = V Σ b_k sin(kπx/x_e + a_k), D_s = D(1 + 0.5 sin(...)) > 0.
struct Fields {
  double v_amp, b1, b2, a1, d_large, d_small, tilt;
  // Drift by state: v_b(x) = v(x)(1 + gain_b) + V bend_b cos(πx/x_e) at nodes c_b; none if empty.
  std::vector<double> states, gain, bend;
};

rc::Gen<double> unit() {
  return rc::gen::map(rc::gen::inRange(-1000, 1001), [](int k) { return k / 1000.0; });
}

Fields random_fields(bool c_dependent) {
  Fields f;
  f.v_amp = std::pow(10.0, 2.0 * *unit());  // Péclet 0.01 … 100 per unit x_e/D
  f.b1 = *unit();
  f.b2 = *unit();
  f.a1 = *unit();
  f.d_large = 1.0;
  f.d_small = c_dependent ? std::pow(10.0, *unit()) : 1.0;
  f.tilt = 0.5 * *unit();
  const int nodes = *rc::gen::inRange(0, 4);
  for (int b = 0; b < nodes; ++b) {
    f.states.push_back((b + 0.5 + 0.4 * *unit()) / nodes);
    f.gain.push_back(1.5 * *unit());
    f.bend.push_back(*unit());
  }
  return f;
}

Transport transport(const Bed& bed, const Fields& f) {
  const double xe = bed.x_end, d = 1e-6, v = f.v_amp * d / xe, pi = std::numbers::pi;
  Transport t;
  t.drift = [=](double x) {
    return v * (f.b1 * std::sin(pi * x / xe + f.a1) + f.b2 * std::sin(2 * pi * x / xe));
  };
  t.diffusivity_large = [=](double x) { return d * f.d_large * (1.0 + f.tilt * x / xe); };
  t.diffusivity_small = [=](double x) { return d * f.d_small * (1.0 + f.tilt * x / xe); };
  t.drift_states = f.states;
  for (std::size_t b = 0; b < f.states.size(); ++b)
    t.drift_by_state.push_back([=, base = t.drift](double x) {
      return base(x) * (1.0 + f.gain[b]) + v * f.bend[b] * std::cos(pi * x / xe);
    });
  return t;
}

std::vector<double> random_state(int n) {
  std::vector<double> c(n);
  for (auto& ci : c) ci = 0.5 + 0.5 * *unit();
  return c;
}

}  // namespace

RC_GTEST_PROP(Bernoulli, ReflectionIdentity, ()) {
  const double z = 50.0 * *unit();
  RC_ASSERT(std::fabs(bernoulli(-z) - bernoulli(z) - z) <= 1e-12 * (1.0 + std::fabs(z)));
  RC_ASSERT(bernoulli(z) > 0.0);
}

RC_GTEST_PROP(Bernoulli, DerivativeMatchesCentralDifference, ()) {
  const double z = 30.0 * *unit();
  const double h = 1e-5;
  const double fd = (bernoulli(z + h) - bernoulli(z - h)) / (2 * h);
  RC_ASSERT(std::fabs(bernoulli_derivative(z) - fd) < 1e-7);
}

TEST(Bernoulli, LimitsAreUpwinding) {
  EXPECT_NEAR(bernoulli(0.0), 1.0, 1e-15);
  EXPECT_NEAR(bernoulli(800.0), 0.0, 1e-300);
  EXPECT_NEAR(bernoulli(-800.0), 800.0, 1e-10);
}

RC_GTEST_PROP(Scheme, ZeroFluxOnDiscreteLogisticProfile, ()) {
  const Bed bed = make_bed(0.07, 0.4);
  const Fields f = random_fields(*rc::gen::arbitrary<bool>());
  const Transport t = transport(bed, f);
  const int n = 40;
  const FiniteVolumeModel model(bed, t, n, 0.5);
  const auto c = discrete_steady_state(bed, t, n, 0.5);
  std::vector<double> rate(n);
  model.rhs(c.data(), rate.data());
  double worst = 0.0, scale = 0.0;
  for (int i = 1; i < n; ++i) {
    worst = std::max(worst, std::fabs(model.face_flux(i, c[i - 1], c[i])));
    scale = std::max(scale, active_area(bed, model.grid().face(i)) * 1e-6 / model.grid().dx);
  }
  RC_ASSERT(worst <= 1e-12 * scale);
}

RC_GTEST_PROP(Scheme, ConservesLargeVolumeForAnyState, (bool c_dependent)) {
  const Bed bed = make_bed(0.07, 0.2 + 0.6 * std::fabs(*unit()));
  const FiniteVolumeModel model(bed, transport(bed, random_fields(c_dependent)), 30, 0.5);
  const auto c = random_state(30);
  std::vector<double> rate(30);
  model.rhs(c.data(), rate.data());
  double sum = 0.0, mag = 0.0;
  for (int i = 0; i < 30; ++i) {
    sum += model.true_cell_volumes()[i] * rate[i];
    mag += std::fabs(model.true_cell_volumes()[i] * rate[i]);
  }
  RC_ASSERT(std::fabs(sum) <= 1e-13 * mag + 1e-300);
}

RC_GTEST_PROP(Scheme, UnitIntervalIsInvariant, (bool c_dependent)) {
  // At c_i = 0 nothing can leave cell i (dc_i/dt >= 0); at c_i = 1 nothing can enter.
  const Bed bed = make_bed(0.07, 0.3);
  const FiniteVolumeModel model(bed, transport(bed, random_fields(c_dependent)), 30, 0.5);
  auto c = random_state(30);
  const int i = *rc::gen::inRange(0, 30);
  const bool at_zero = *rc::gen::arbitrary<bool>();
  c[i] = at_zero ? 0.0 : 1.0;
  std::vector<double> rate(30);
  model.rhs(c.data(), rate.data());
  if (at_zero) RC_ASSERT(rate[i] >= 0.0);
  else RC_ASSERT(rate[i] <= 0.0);
}

RC_GTEST_PROP(Scheme, AnalyticJacobianMatchesFiniteDifferences, (bool c_dependent)) {
  const Bed bed = make_bed(0.07, 0.5);
  const FiniteVolumeModel model(bed, transport(bed, random_fields(c_dependent)), 24, 0.5);
  auto c = random_state(24);
  for (auto& ci : c) ci = 0.05 + 0.9 * ci;
  RC_ASSERT(jacobian_mismatch(model, c) < 1e-6);
}

TEST(Scheme, PerturbedJacobianFaultIsVisible) {
  const Bed bed = make_bed(0.07, 0.5);
  Transport t;
  t.drift = [](double x) { return 1e-5 * x / 0.07; };
  t.diffusivity_large = t.diffusivity_small = [](double) { return 1e-6; };
  const FiniteVolumeModel model(bed, t, 24, 0.5, Fault::jacobian_perturbed);
  EXPECT_GT(jacobian_mismatch(model, std::vector<double>(24, 0.4)), 1e-3);
}

TEST(Scheme, VanishingDiffusionIsUpwinding) {
  const Bed bed = make_bed(0.07, 0.5);
  Transport t;
  t.drift = [](double) { return 2e-4; };
  t.diffusivity_large = t.diffusivity_small = [](double) { return 0.0; };
  const FiniteVolumeModel model(bed, t, 10, 0.5);
  const double a = active_area(bed, model.grid().face(3));
  EXPECT_NEAR(model.face_flux(3, 0.3, 0.6), a * 2e-4 * 0.3 * (1 - 0.6), 1e-18);
}

TEST(Scheme, FaultNamesRoundTrip) {
  for (const auto& name : fault_names()) EXPECT_EQ(fault_name(parse_fault(name)), name);
  EXPECT_THROW(parse_fault("no-such-fault"), std::invalid_argument);
}
