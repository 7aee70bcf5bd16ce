// Laws of the transient that hold for all inputs (issue 4 §3), over random fields with RapidCheck:
// species swap gives I → −I, mirror-symmetric input a mirror-symmetric solution, v, D → s v, s D
// the same steady state and t_half/s, −I_max(f, 1 − φ) <= I(t) <= I_max(f, φ), conservation.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <numbers>

#include "reduced/discretisation.hpp"
#include "reduced/transient.hpp"

using namespace reduced;

namespace {

rc::Gen<double> in(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange(0, 1001), [=](int k) { return lo + (hi - lo) * k / 1000.0; });
}

struct Case {
  Bed bed;
  Transport transport;
  double phi;
};

// v = V[b1 sin(πξ) + b2 sin(2πξ + a)] (+ symmetric part only if `mirror`), D_S = D, D_L = r D.
Case random_case(bool mirror) {
  Case c;
  c.bed = make_bed(0.07, *in(0.1, 0.75));
  c.phi = *in(0.2, 0.8);
  const double xe = c.bed.x_end, d = 1e-6, pi = std::numbers::pi;
  const double v = *in(-30.0, 30.0) * d / xe, b2 = *in(-1.0, 1.0), a = mirror ? 0.0 : *in(0.0, 3.0);
  const double ratio = *rc::gen::element(1.0, 0.5, 2.0), tilt = mirror ? 0.0 : *in(-0.4, 0.4);
  c.transport.drift = [=](double x) {
    const double xi = x / xe;
    return v * (std::sin(pi * xi) + b2 * (mirror ? std::sin(3 * pi * xi) : std::sin(2 * pi * xi + a)));
  };
  c.transport.diffusivity_small = [=](double x) { return d * (1.0 + tilt * x / xe); };
  c.transport.diffusivity_large = [=](double x) { return ratio * d * (1.0 + tilt * x / xe); };
  return c;
}

TransientResult run(const Case& c, const Transport& t, double phi, bool half = false) {
  const FiniteVolumeModel model(c.bed, t, 40, phi);
  TransientOptions o;
  o.rel_tol = 1e-9;
  o.abs_tol = 1e-12;
  o.keep_profiles = false;
  o.find_half_time = half;
  return run_transient(model, o);
}

}  // namespace

RC_GTEST_PROP(Transient, SwappingSpeciesNegatesIndex, ()) {
  const Case c = random_case(false);
  const auto a = run(c, c.transport, c.phi);
  const auto b = run(c, species_swapped(c.transport), 1.0 - c.phi);
  const size_t n = std::min(a.index.size(), b.index.size());
  for (size_t k = 0; k < n; ++k) RC_ASSERT(std::fabs(a.index[k] + b.index[k]) < 1e-6);
}

RC_GTEST_PROP(Transient, MirrorSymmetricInputGivesMirrorSymmetricSolution, ()) {
  const Case c = random_case(true);
  const auto r = run(c, c.transport, c.phi);
  const auto& s = r.final_state;
  for (size_t i = 0; i < s.size(); ++i) RC_ASSERT(std::fabs(s[i] - s[s.size() - 1 - i]) < 1e-8);
}

RC_GTEST_PROP(Transient, ScalingKeepsSteadyStateAndDividesHalfTime, ()) {
  const Case c = random_case(false);
  const double s = *in(0.1, 20.0);
  const Transport fast = scaled(c.transport, s);
  // The zero-flux state is the same (exactly: same v/D at every face).
  const auto ss_a = discrete_steady_state(c.bed, c.transport, 40, c.phi);
  const auto ss_b = discrete_steady_state(c.bed, fast, 40, c.phi);
  for (size_t i = 0; i < ss_a.size(); ++i) RC_ASSERT(std::fabs(ss_a[i] - ss_b[i]) < 1e-12);
  // The whole transient is c_s(x, t) = c(x, s t): compare at the scaled sample times.
  const auto a = run(c, c.transport, c.phi, true);
  const FiniteVolumeModel model(c.bed, fast, 40, c.phi);
  TransientOptions o;
  o.rel_tol = 1e-9;
  o.abs_tol = 1e-12;
  o.keep_profiles = false;
  for (size_t k = 1; k < a.times.size(); ++k) o.sample_times.push_back(a.times[k] / s);
  const auto b = run_transient(model, o);
  RC_ASSERT(b.index.size() == a.index.size());
  for (size_t k = 0; k < a.index.size(); ++k) RC_ASSERT(std::fabs(a.index[k] - b.index[k]) < 1e-6);
  for (size_t i = 0; i < a.final_state.size(); ++i)
    RC_ASSERT(std::fabs(a.final_state[i] - b.final_state[i]) < 1e-6);
  if (std::fabs(a.index_final) > 1e-3) RC_ASSERT(std::fabs(s * b.t_half / a.t_half - 1.0) < 1e-4);
}

RC_GTEST_PROP(Transient, IndexStaysWithinPerfectSegregationBounds, ()) {
  const Case c = random_case(false);
  const auto r = run(c, c.transport, c.phi);
  RC_ASSERT(r.index_max <= perfect_segregation_index(c.bed, c.phi));
  RC_ASSERT(r.index_min >= -perfect_segregation_index(c.bed, 1.0 - c.phi));
  RC_ASSERT(r.max_volume_error < 1e-10);
  // The semi-discrete scheme keeps c in [0, 1] exactly (an M-matrix); the time integrator only
  // to its tolerance: CVODE holds the local error estimate to abs_tol = 1e-12 in a weighted RMS
  // norm, so a single component can overshoot by a small multiple of it (seed
  // 5529795851738647651 gave c_min = -1.08e-12). Bound: 10 abs_tol. The injected faults move c
  // out of [0, 1] by O(1).
  RC_ASSERT(r.c_min >= -1e-11);
  RC_ASSERT(r.c_max <= 1.0 + 1e-11);
}
