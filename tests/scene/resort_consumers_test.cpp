// Holders of per-particle state by index (the drift tracker, the trajectory averager) follow a
// re-sort through permute(): observing a permuted bed after permute() gives the statistics of
// the unpermuted one (to round-off: the sums within one observation run in slot order).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "dem/analysis/drift.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/analysis/trajectories.hpp"

namespace {
constexpr double kOmega = 1.5707963, kR = 0.035;

// Particles in a slab below the axis that alternate between solid-body rotation and a downhill
// flow with an axial drift, each on its own phase.
struct Bed {
  dem::Particles p;
  std::vector<double> phase;
  explicit Bed(int n) {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < n; ++i) {
      p.add({0.02 * u(rng), 0.01 * u(rng), -0.01 + 0.005 * u(rng)}, 1e-3, 1000.0, i % 2 ? dem::kLarge : dem::kSmall);
      phase.push_back(0.5 * (1 + u(rng)));
    }
  }
  void advance(double t, double dt) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool flowing = std::fmod(t + phase[i], 0.4) < 0.1;
      const dem::Vec3 r = p.position(i);
      dem::Vec3 v{0.0, -kOmega * r.z, kOmega * r.y};
      if (flowing) v = v + dem::Vec3{(p.species[i] ? 0.01 : -0.01) + 0.002 * std::sin(1e3 * r.y), -0.1, 0.0};
      p.set_velocity(i, v);
      p.x[i] += dt * v.x;  // axial drift only: the bed stays where the start points are
    }
  }
};

dem::Particles permuted(const dem::Particles& p, const std::vector<std::size_t>& order) {
  dem::Particles q = p;
  q.permute(order);
  return q;
}

void expect_close(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-12 * (1.0 + std::fabs(a[k]))) << k;
}
}  // namespace

TEST(ResortConsumers, TrackerAndAveragerStatisticsAreUnchangedByAPermutation) {
  Bed bed(400);
  const std::size_t n = bed.p.size();
  const auto criterion = dem::PassCriterion::for_tumbler(kOmega, kR);
  dem::PassTracker plain(n, -kR, kR, 10, criterion), sorted(n, -kR, kR, 10, criterion);
  for (auto* t : {&plain, &sorted}) t->add_window({"w", 0.5, 2.0});
  dem::TrajectorySettings ts = dem::TrajectorySettings::for_tumbler(kR, 15.0, 0.005);
  ts.from = 0.2;
  ts.to = 1.5;
  ts.follow = 0.5;
  ts.radius = 5e-3;
  dem::TrajectoryAverager tplain(n, ts), tsorted(n, ts);
  std::vector<std::size_t> order(n);  // slot k of the permuted view holds particle order[k]
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(9);
  const double dt = 0.005;
  for (std::uint64_t tick = 0; tick < 500; ++tick) {
    const double t = static_cast<double>(tick) * dt;
    bed.advance(t, dt);
    if (tick % 37 == 5) {  // a "re-sort": a new order, handed on as the change from the last
      std::vector<std::size_t> next = order;
      std::shuffle(next.begin(), next.end(), rng);
      std::vector<std::size_t> slot_of(n), change(n);
      for (std::size_t k = 0; k < n; ++k) slot_of[order[k]] = k;
      for (std::size_t k = 0; k < n; ++k) change[k] = slot_of[next[k]];
      sorted.permute(change);
      tsorted.permute(change);
      order = next;
    }
    const dem::Particles view = permuted(bed.p, order);
    plain.observe(t, bed.p, kOmega);
    sorted.observe(t, view, kOmega);
    tplain.observe(tick, bed.p, kOmega);
    tsorted.observe(tick, view, kOmega);
  }
  ASSERT_GT(plain.passes(), 100u);
  EXPECT_EQ(plain.passes(), sorted.passes());
  EXPECT_EQ(plain.window_passes(0), sorted.window_passes(0));
  EXPECT_EQ(plain.in_layer(), sorted.in_layer());
  for (const auto& [a, b] : {std::pair{plain.table(), sorted.table()}, {plain.window_table(0), sorted.window_table(0)}}) {
    ASSERT_FALSE(a.x_m.empty());
    expect_close(a.x_m, b.x_m);
    expect_close(a.mean_dx_small_m, b.mean_dx_small_m);
    expect_close(a.mean_dx_large_m, b.mean_dx_large_m);
    expect_close(a.var_dx_small_m2, b.var_dx_small_m2);
    expect_close(a.pass_period_s, b.pass_period_s);
    expect_close(a.n_small, b.n_small);
  }
  const auto ra = tplain.result(), rb = tsorted.result();
  ASSERT_EQ(ra.size(), rb.size());
  double started = 0;
  for (std::size_t k = 0; k < ra.size(); ++k) {
    started += ra[k].started;
    EXPECT_EQ(ra[k].started, rb[k].started);
    EXPECT_EQ(ra[k].ended, rb[k].ended);
    expect_close(ra[k].dx, rb[k].dx);
    expect_close(ra[k].dz, rb[k].dz);
    expect_close(ra[k].count, rb[k].count);
  }
  EXPECT_GT(started, 10.0);
}
