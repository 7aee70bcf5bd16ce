// Averaged trajectories (paper Figs. 9, 10) on a prescribed kinematic field: tracers that appear
// in the start ball at known ticks and then follow a prescribed path G_s(τ) must average to G_s
// exactly, with the end of the first pass where the prescribed field re-enters the layer; tracers
// outside the ball, outside the start window or not flowing must not start; a bed in solid-body
// rotation starts nothing; the checkpoint continues bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "dem/analysis/analysis.hpp"
#include "dem/engine/binary_io.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/analysis/trajectories.hpp"

using dem::Vec3;

namespace {
constexpr double kOmega = 1.5707963, kR = 0.035, kDt = 0.005;
constexpr int kFlowTicks = 40, kPassTicks = 120;  // flowing for 0.2 s, re-entry at 0.6 s
constexpr long kFollowTicks = 200;                 // followed 1 s, then parked again

Vec3 path(int sp, double tau) {  // G_s(τ): curved, species-dependent
  const double a = sp ? 2e-3 : 4e-3, b = sp ? 0.01 : 0.02;
  return {a * std::sin(std::numbers::pi * tau / 0.6), -0.01 * tau, -b * tau * tau};
}

dem::TrajectorySettings settings() {
  dem::TrajectorySettings s;
  s.tumbler_radius = kR;
  s.x_starts = {0.0, 0.01};
  s.follow = 1.0;
  s.interval = kDt;
  s.criterion = dem::PassCriterion::for_tumbler(kOmega, kR);
  return s;
}

struct Tracer {
  std::size_t index;
  int point;
  long appear;  // tick at which it appears at the start point + offset
  Vec3 offset;
  bool flowing_at_start = true;
};

struct Scene {
  dem::Particles p;
  std::vector<Tracer> tracers;
  std::vector<Vec3> points;
  Scene(double tilt_deg, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double t = std::tan(tilt_deg * std::numbers::pi / 180.0);
    // A static bed top: particles whose tops lie on z = -0.006 + y tan β.
    for (int i = 0; i < 3000; ++i) {
      const double x = 0.015 * u(rng), y = 0.02 * u(rng);
      p.add({x, y, -0.006 + y * t - 1e-3}, 1e-3, 1000.0, i % 2);
    }
    const dem::FreeSurface fs = dem::fit_free_surface(p, kR);
    for (double x : settings().x_starts) points.push_back(dem::trajectory_start_point(fs.z0, fs.angle_deg, x, 3e-3));
  }
  void add_tracer(int point, int sp, long appear, const Vec3& offset, bool flowing = true) {
    const std::size_t i = p.add({0.03, 0.0, -0.02}, 1e-3, 1000.0, sp);  // parked far away
    tracers.push_back({i, point, appear, offset, flowing});
  }
  void move(long tick) {
    for (const auto& tr : tracers) {
      const long k = tick - tr.appear;
      const int sp = p.species[tr.index];
      Vec3 r{0.03, 0.0, -0.02};
      if (k >= 0 && k <= kFollowTicks) r = points[static_cast<std::size_t>(tr.point)] + tr.offset + path(sp, static_cast<double>(k) * kDt);
      p.set_position(tr.index, r);
      Vec3 v{0.0, -kOmega * r.z, kOmega * r.y};  // solid body: in the bed
      const bool flowing = k >= 0 && k <= kFollowTicks && ((k < kFlowTicks && tr.flowing_at_start) || k >= kPassTicks);
      if (flowing) v.y -= 0.3;
      p.set_velocity(tr.index, v);
    }
    for (std::size_t i = 0; i < p.size(); ++i) {  // the bed particles: solid body, not moved
      bool tracer = false;
      for (const auto& tr : tracers) tracer = tracer || tr.index == i;
      if (!tracer) p.set_velocity(i, Vec3{0.0, -kOmega * p.z[i], kOmega * p.y[i]});
    }
  }
};
}  // namespace

TEST(Trajectories, StartPointIsTheChordMidpointBelowTheSurface) {
  // Flat surface z = -5 mm: the midpoint is (x, 0, -5 mm), 3 mm below it (x, 0, -8 mm).
  const Vec3 a = dem::trajectory_start_point(-5e-3, 0.0, 0.01, 3e-3);
  EXPECT_NEAR(a.x, 0.01, 1e-15);
  EXPECT_NEAR(a.y, 0.0, 1e-15);
  EXPECT_NEAR(a.z, -8e-3, 1e-15);
  // Tilted: at depth 3 mm along the normal, and the surface point above it is the point of the
  // line nearest the axis (|m| = |z0| cos β).
  dem::FreeSurface s;
  s.z0 = -7e-3;
  s.angle_deg = 30.0;
  const Vec3 b = dem::trajectory_start_point(s.z0, s.angle_deg, 0.0, 3e-3);
  EXPECT_NEAR(s.depth(b), 3e-3, 1e-15);
  const Vec3 m = b + 3e-3 * s.normal();
  EXPECT_NEAR(std::hypot(m.y, m.z), 7e-3 * std::cos(std::numbers::pi / 6), 1e-15);
  EXPECT_NEAR(s.depth(m), 0.0, 1e-15);
}

TEST(Trajectories, UpstreamStartPointLiesUpTheChord) {
  // Tilted surface in a sphere of R = 3 cm, slice x = 1 cm: the chord's half-length is
  // sqrt(R² − x² − m²) with m the distance of its midpoint from the axis. Chord position 1 puts
  // the surface point on the slice's circle at the upper end; 0.5 halfway there; −1 the lower end.
  dem::FreeSurface s;
  s.z0 = -7e-3;
  s.angle_deg = 30.0;
  const double R = 0.03, x = 0.01, depth = 3e-3;
  const Vec3 mid = dem::trajectory_start_point(s.z0, s.angle_deg, x, depth, R, 0.0) + depth * s.normal();
  const double m = std::hypot(mid.y, mid.z), half = std::sqrt(R * R - x * x - m * m);
  for (double u : {1.0, 0.5, -1.0}) {
    const Vec3 q = dem::trajectory_start_point(s.z0, s.angle_deg, x, depth, R, u);
    EXPECT_NEAR(s.depth(q), depth, 1e-15) << u;
    const Vec3 top = q + depth * s.normal();  // the chord point above it
    EXPECT_NEAR(top.x, x, 1e-15);
    EXPECT_NEAR(norm(top - mid), std::fabs(u) * half, 1e-15) << u;
    EXPECT_EQ(top.z > mid.z, u > 0) << "upstream is the upper end, u = " << u;
    if (std::fabs(u) == 1.0) {
      EXPECT_NEAR(norm(top), R, 1e-15) << "the chord ends on the sphere";
    }
  }
  // The tumbler settings: the midpoints, and with upstream also halfway up at the same x.
  const auto plain = dem::TrajectorySettings::for_tumbler(R, 15, 0.005);
  const auto both = dem::TrajectorySettings::for_tumbler(R, 15, 0.005, true);
  ASSERT_EQ(plain.x_starts.size(), 4u);
  ASSERT_EQ(both.x_starts.size(), 8u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(both.x_starts[k + 4], both.x_starts[k]);
    EXPECT_EQ(both.chord[k], 0.0);
    EXPECT_EQ(both.chord[k + 4], 0.5);
  }
}

TEST(Trajectories, AverageEqualsThePrescribedPathAndPassEnd) {
  for (double tilt : {0.0, 30.0}) {
    Scene sc(tilt, 3);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int expected[2][2] = {{0, 0}, {0, 0}};
    for (int point = 0; point < 2; ++point)
      for (int sp = 0; sp < 2; ++sp)
        for (int j = 0; j < 25; ++j) {
          const long appear = 400 + 40 * j + 7 * sp + point;  // ticks 400…1400: t = 2…7 s
          Vec3 o{u(rng), u(rng), u(rng)};
          o = o * (0.9e-3 / std::sqrt(3.0));
          sc.add_tracer(point, sp, appear, o);
          if (static_cast<double>(appear) * kDt <= 6.0) ++expected[point][sp];
        }
    // Negative controls: too far (1.2 mm), too early (t = 1.5 s), not flowing.
    sc.add_tracer(0, 0, 600, {1.2e-3, 0, 0});
    sc.add_tracer(0, 1, 300, {0, 0, 0});
    sc.add_tracer(1, 0, 700, {0, 0, 0}, false);
    dem::TrajectoryAverager avg(sc.p.size(), settings());
    for (long tick = 0; tick <= 1700; ++tick) {
      sc.move(tick);
      avg.observe(static_cast<std::uint64_t>(tick), sc.p, kOmega);
    }
    const auto res = avg.result();
    ASSERT_EQ(res.size(), 4u);
    for (const auto& a : res) {
      SCOPED_TRACE("tilt " + std::to_string(tilt) + " point " + std::to_string(a.point) + " species " + std::to_string(a.species));
      EXPECT_EQ(a.started, expected[a.point][a.species]);
      EXPECT_EQ(a.ended, a.started);
      const Vec3 P = sc.points[static_cast<std::size_t>(a.point)];
      EXPECT_NEAR(a.x0, P.x, 1e-15);
      EXPECT_NEAR(a.z0, P.z, 1e-15);
      for (std::size_t k = 0; k < a.tau.size(); ++k) {
        if (a.count[k] == 0) continue;
        const Vec3 g = path(a.species, a.tau[k]);
        EXPECT_NEAR(a.dx[k], g.x, 1e-12) << k;
        EXPECT_NEAR(a.dy[k], g.y, 1e-12) << k;
        EXPECT_NEAR(a.dz[k], g.z, 1e-12) << k;
      }
      EXPECT_EQ(a.count.front(), a.started);
      EXPECT_NEAR(a.end_tau, kPassTicks * kDt, 1e-12);
      const Vec3 ge = path(a.species, kPassTicks * kDt);
      EXPECT_NEAR(a.end_dx, ge.x, 1e-12);
      EXPECT_NEAR(a.end_dz, ge.z, 1e-12);
    }
  }
}

TEST(Trajectories, SolidBodyRotationStartsNothing) {
  Scene sc(0.0, 4);
  for (int j = 0; j < 20; ++j) sc.add_tracer(j % 2, j % 2, 400 + 10 * j, {0, 0, 0}, false);
  // These tracers never flow: they also never re-enter.
  for (auto& t : sc.tracers) t.appear = 400;
  dem::TrajectoryAverager avg(sc.p.size(), settings());
  for (long tick = 0; tick <= 1300; ++tick) {
    sc.move(tick);
    // Undo the re-entry kick: pure solid-body rotation for everyone.
    for (std::size_t i = 0; i < sc.p.size(); ++i)
      sc.p.set_velocity(i, Vec3{0.0, -kOmega * sc.p.z[i], kOmega * sc.p.y[i]});
    avg.observe(static_cast<std::uint64_t>(tick), sc.p, kOmega);
  }
  for (const auto& a : avg.result()) {
    EXPECT_EQ(a.started, 0);
    EXPECT_TRUE(std::isnan(a.end_tau));
  }
  EXPECT_EQ(avg.active(), 0u);
}

TEST(Trajectories, CheckpointContinuesExactly) {
  Scene sc(20.0, 5);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int j = 0; j < 30; ++j) sc.add_tracer(j % 2, (j / 2) % 2, 400 + 30 * j, Vec3{u(rng), u(rng), u(rng)} * 4e-4);
  dem::TrajectoryAverager a(sc.p.size(), settings()), b(0, settings());
  std::stringstream ckpt;
  for (long tick = 0; tick <= 1700; ++tick) {
    sc.move(tick);
    a.observe(static_cast<std::uint64_t>(tick), sc.p, kOmega);
    if (tick == 900) {
      a.save(ckpt);
      b.load(ckpt);
      EXPECT_TRUE(b.recorded());
    }
    if (tick > 900) b.observe(static_cast<std::uint64_t>(tick), sc.p, kOmega);
  }
  const auto ra = a.result(), rb = b.result();
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t c = 0; c < ra.size(); ++c) {
    EXPECT_EQ(ra[c].started, rb[c].started);
    EXPECT_GT(ra[c].started, 0);
    for (std::size_t k = 0; k < ra[c].dx.size(); ++k) {
      if (std::isnan(ra[c].dx[k])) continue;
      EXPECT_EQ(ra[c].dx[k], rb[c].dx[k]);
      EXPECT_EQ(ra[c].dz[k], rb[c].dz[k]);
    }
    EXPECT_EQ(ra[c].end_dx, rb[c].end_dx);
  }
  // A checkpoint without the section (older runs) loads as "not recorded".
  std::stringstream empty;
  dem::binary::put(empty, std::uint64_t{42});
  dem::TrajectoryAverager c(0, settings());
  c.load(empty);
  EXPECT_FALSE(c.recorded());
}
