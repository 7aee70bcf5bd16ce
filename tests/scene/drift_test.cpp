// Per-pass drift statistics from synthetic trajectories moved by a prescribed kinematic field:
// the tracker must return the prescribed drift, its variance and the pass period; a bed in pure
// solid-body rotation has no flowing particles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/analysis/drift.hpp"
#include "dem/tumbler/filling.hpp"

using dem::Vec3;

namespace {
constexpr double kOmega = 1.5707963, kR = 0.035;

// Each particle cycles: a bed phase (velocity exactly ω x̂ × r) of `bed` seconds, then a flowing
// phase of `flow` seconds (velocity ω x̂ × r + 0.1 m/s downhill) during which x moves by the
// prescribed drift a_s + b_s x_entry + noise (uniform ±h).
struct Synthetic {
  double bed = 0.3, flow = 0.1, h = 0.5e-3;
  double a[2] = {-1e-3, 1.5e-3}, b[2] = {0.02, -0.01};  // small, large
};

void run(const Synthetic& s, dem::PassTracker& tracker, int particles, int passes, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dem::Particles p;
  std::vector<double> phase, x_entry, target;
  for (int i = 0; i < particles; ++i) {
    p.add({0.01 * u(rng), 0.0, -0.02}, 1e-3, 1000.0, i % 2 ? dem::kLarge : dem::kSmall);
    phase.push_back(0.5 * (1 + u(rng)) * (s.bed + s.flow));  // staggered starts
    x_entry.push_back(p.x.back());
    target.push_back(p.x.back());
  }
  const double dt = 0.002, cycle = s.bed + s.flow;
  for (double t = 0; t < passes * cycle; t += dt) {
    for (int i = 0; i < particles; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double tau = std::fmod(t + phase[k], cycle);
      const int sp = p.species[k] == dem::kLarge ? 1 : 0;
      const Vec3 r = p.position(k);
      Vec3 v{0.0, -kOmega * r.z, kOmega * r.y};
      if (tau >= s.bed) {  // flowing: move x linearly to the pass's target
        if (tau - dt < s.bed) {
          x_entry[k] = p.x[k];
          target[k] = p.x[k] + s.a[sp] + s.b[sp] * p.x[k] + s.h * u(rng);
        }
        v.y -= 0.1;
        p.x[k] = x_entry[k] + (target[k] - x_entry[k]) * std::min(1.0, (tau - s.bed + dt) / s.flow);
      }
      p.set_velocity(k, v);
    }
    tracker.observe(t, p, kOmega);
  }
}
}  // namespace

TEST(PassTracker, RecoversThePrescribedDriftVarianceAndPeriod) {
  const Synthetic s;
  dem::PassTracker tracker(4000, -kR, kR, 14, dem::PassCriterion::for_tumbler(kOmega, kR));
  run(s, tracker, 4000, 12, 7);
  const auto d = tracker.table(30);
  ASSERT_GE(d.x_m.size(), 4u);
  const double w = 2 * kR / 14;
  for (std::size_t k = 0; k < d.x_m.size(); ++k) {
    // Entries spread over the bin: the linear part is known to within b w / 2.
    const double ref_s = s.a[0] + s.b[0] * d.x_m[k], ref_l = s.a[1] + s.b[1] * d.x_m[k];
    EXPECT_NEAR(d.mean_dx_small_m[k], ref_s, 4 * d.se_dx_small_m[k] + std::fabs(s.b[0]) * w / 2) << k;
    EXPECT_NEAR(d.mean_dx_large_m[k], ref_l, 4 * d.se_dx_large_m[k] + std::fabs(s.b[1]) * w / 2) << k;
    // Variance of uniform noise ±h is h²/3, plus the spread of b x over the bin (≤ (b w)²/12).
    EXPECT_NEAR(d.var_dx_small_m2[k], s.h * s.h / 3, 0.35 * s.h * s.h / 3 + std::pow(s.b[0] * w, 2) / 12) << k;
    // Passes last one cycle, measured to within one observation interval.
    EXPECT_NEAR(d.pass_period_small_s[k], s.bed + s.flow, 0.004);
    EXPECT_NEAR(d.pass_period_large_s[k], s.bed + s.flow, 0.004);
  }
  EXPECT_GT(tracker.passes(), 30000u);
}

TEST(PassTracker, SolidBodyRotationHasNoFlowingParticles) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dem::Particles p;
  for (int i = 0; i < 2000; ++i) p.add({kR * 0.8 * u(rng), kR * 0.5 * u(rng), -kR * 0.5 * (1 + u(rng)) / 2}, 1e-3, 1000.0, i % 2);
  dem::PassTracker tracker(p.size(), -kR, kR, 10, dem::PassCriterion::for_tumbler(kOmega, kR));
  for (int step = 0; step < 200; ++step) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      // Solid-body rotation plus the slow creep of a packing, 5 % of ω R.
      const Vec3 creep = Vec3{u(rng), u(rng), u(rng)} * (0.05 * kOmega * kR / std::sqrt(3.0));
      p.set_velocity(i, Vec3{0.0, -kOmega * p.z[i], kOmega * p.y[i]} + creep);
    }
    tracker.observe(0.01 * step, p, kOmega);
  }
  EXPECT_EQ(tracker.in_layer(), 0u);
  EXPECT_EQ(tracker.passes(), 0u);
  EXPECT_TRUE(tracker.table(1).x_m.empty());
}
