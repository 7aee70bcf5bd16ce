// The tumbler scene's geometry and analysis against exact results: the rough wall's layer,
// the segregation index of perfect three-band beds against the analytic I_max(f, φ), the
// plane-intersection profile of known configurations, and the settled test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <random>
#include <sstream>
#include <tuple>

#include "dem/analysis/analysis.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/tumbler/rough_wall.hpp"
#include "dem/tumbler/run.hpp"
#include "dem/tumbler/scene.hpp"
#include "reduced/geometry.hpp"

using dem::Vec3;

TEST(RoughWall, IsACloselyPackedMonolayerWithNoHoleAFlowingParticleFitsThrough) {
  for (auto lattice : {dem::RoughLattice::rings, dem::RoughLattice::fibonacci})
    for (double dw : {1.5e-3, 2e-3, 4e-3}) {
      const auto w = dem::make_rough_wall(0.035, dw, lattice);
      const auto st = dem::rough_wall_stats(w);
      const char* name = lattice == dem::RoughLattice::fibonacci ? "fibonacci" : "rings";
      // Centres at R + d_w/2: the inner envelope is the tumbler radius.
      for (const Vec3& c : w.centres) ASSERT_NEAR(norm(c), 0.035 + dw / 2, 1e-12);
      // Neighbours touch or overlap slightly (a relaxed layer is jammed, not hexagonal).
      EXPECT_GT(st.nearest_mean / dw, 0.85) << name << " d_w = " << dw;
      EXPECT_LE(st.nearest_max / dw, 1.0) << name << " d_w = " << dw;
      EXPECT_GT(st.nearest_min / dw, 0.8) << name;
      EXPECT_GT(st.coverage, 0.85) << name;  // hexagonal close packing: 0.907
      // Hexagonal packing leaves holes of (1/√3 − 1/2) d_w = 0.077 d_w; the lattice's defects more.
      EXPECT_GT(st.largest_hole_radius, 0.07 * dw) << name;
      EXPECT_LT(st.largest_hole_radius, 0.25 * dw) << name << " d_w = " << dw;
      // The smallest flowing particle (2 mm − 5 %) cannot pass: its radius exceeds every hole.
      EXPECT_LT(st.largest_hole_radius, 0.95e-3) << name << " d_w = " << dw;
      std::printf("%s d_w = %.1f mm: %zu particles, spacing %.3f / %.3f / %.3f d_w, coverage %.3f, largest hole %.3f d_w\n",
                  name, dw * 1e3, st.count, st.nearest_mean / dw, st.nearest_min / dw, st.nearest_max / dw,
                  st.coverage, st.largest_hole_radius / dw);
    }
}

TEST(RoughWall, RingLayerIsSymmetricUnderXToMinusX) {
  // The tumbler and its rotation are symmetric under x -> -x; the default layer is too, exactly:
  // every centre off the equator has its mirror image among the centres.
  for (double R : {0.035, 0.07})
    for (double dw : {2e-3, 4e-3}) {
      const auto w = dem::make_rough_wall(R, dw);
      std::set<std::tuple<double, double, double>> at;
      std::size_t north = 0, south = 0;
      for (const Vec3& c : w.centres) {
        at.insert({c.x, c.y, c.z});
        north += c.x > 0;
        south += c.x < 0;
      }
      EXPECT_EQ(north, south);
      for (const Vec3& c : w.centres) ASSERT_EQ(at.count({-c.x, c.y, c.z}), 1u) << "R = " << R << " d_w = " << dw;
    }
}

// A layer whose hexagonal rows lean the same way on both hemispheres is a screw about the axis it
// turns on, which the tumbler is not (the relaxed Fibonacci lattice, measured: mean Im ψ6 of
// 0.78-0.85 over |x| < 0.6 R_c at R = 7 cm, the same sign on both hemispheres; the R = 7 cm rough
// run on it ended one-sided, docs/results.md). The default ring layer is mirrored,
// so its hemispheres have opposite handedness by construction; this holds each zone of one
// hemisphere to a handedness far below the Fibonacci lattice's, and shows that the measure sees it.
TEST(RoughWall, RingLayerHasNoScrewTheFibonacciLatticeDoes) {
  const double zones[][2] = {{0.0, 0.3}, {0.3, 0.6}, {0.6, 0.9}};
  for (double R : {0.035, 0.07}) {
    const auto rings = dem::make_rough_wall(R, 2e-3);
    const auto fib = dem::make_rough_wall(R, 2e-3, dem::RoughLattice::fibonacci);
    double fib_worst = 0.0;
    for (const auto& z : zones) {
      const auto m = dem::rough_wall_handedness(rings, +1, z[0], z[1]);
      const auto mm = dem::rough_wall_handedness(rings, -1, z[0], z[1]);
      const auto f = dem::rough_wall_handedness(fib, +1, z[0], z[1]);
      const auto fm = dem::rough_wall_handedness(fib, -1, z[0], z[1]);
      std::printf("R = %.3f m, |x|/R_c in [%.1f, %.1f): rings Im psi6 %+.3f / %+.3f (|psi6| %.2f, %zu centres), "
                  "fibonacci %+.3f / %+.3f (|psi6| %.2f)\n",
                  R, z[0], z[1], m.mean_im, mm.mean_im, m.mean_abs, m.count, f.mean_im, fm.mean_im, f.mean_abs);
      ASSERT_GT(m.count, 100u);
      // Mirrored: the hemispheres' handedness is opposite (to rounding).
      EXPECT_NEAR(m.mean_im, -mm.mean_im, 1e-9);
      EXPECT_LT(std::fabs(m.mean_im), 0.05) << "R = " << R << " zone " << z[0];
      // The Fibonacci lattice: where it leans clearly, the same way on both hemispheres, a screw.
      if (std::fabs(f.mean_im) > 0.3) EXPECT_GT(f.mean_im * fm.mean_im, 0.0) << "R = " << R << " zone " << z[0];
      fib_worst = std::max(fib_worst, std::fabs(f.mean_im));
    }
    EXPECT_GT(fib_worst, 0.4) << "the measure no longer sees the Fibonacci lattice's screw, R = " << R;
  }
}

TEST(RoughWall, LargestHoleOfAnIcosahedronIsItsFaceCentre) {
  // Twelve touching spheres on the vertices of an icosahedron: the largest hole is at the centre
  // of a face (the point of the sphere above the face's centroid), whose distance to the face's
  // three vertices less d_w/2 is the hole's radius.
  const double phi = (1 + std::sqrt(5.0)) / 2, rc = 0.01;
  dem::RoughWall w;
  for (double a : {-1.0, 1.0})
    for (double b : {-phi, phi}) {
      w.centres.push_back(Vec3{0, a, b});
      w.centres.push_back(Vec3{a, b, 0});
      w.centres.push_back(Vec3{b, 0, a});
    }
  for (Vec3& c : w.centres) c = c * (rc / norm(c));
  const Vec3 v0 = w.centres[0];  // (0, −1, −φ)
  std::vector<Vec3> adjacent;  // the vertices one edge away
  double edge = INFINITY;
  for (const Vec3& c : w.centres)
    if (norm(c - v0) > 0) edge = std::min(edge, norm(c - v0));
  for (const Vec3& c : w.centres)
    if (std::fabs(norm(c - v0) - edge) < 1e-12) adjacent.push_back(c);
  ASSERT_EQ(adjacent.size(), 5u);
  Vec3 face_mate;  // a vertex adjacent to both v0 and adjacent[0]
  for (const Vec3& c : adjacent)
    if (std::fabs(norm(c - adjacent[0]) - edge) < 1e-12) face_mate = c;
  const Vec3 centroid = (v0 + adjacent[0] + face_mate) / 3.0;
  const Vec3 q = centroid * (rc / norm(centroid));
  w.particle_radius = 0.5 * edge;
  w.centre_radius = rc;
  w.inner_radius = rc - w.particle_radius;
  const double expected = norm(q - v0) - w.particle_radius;
  EXPECT_NEAR(dem::rough_wall_stats(w, 1000).largest_hole_radius, expected, 1e-12 * rc);
}

namespace {
// A bed of equal spheres on a cubic lattice filling the sphere below the flat free surface at
// fill f, a share φ labelled large: at the poles (perfect LSL) or at the equator (perfect SLS).
dem::Particles perfect_bands(double R, double f, double phi, double d, bool lsl) {
  const auto bed = reduced::make_bed(R, f);
  std::vector<Vec3> pts;
  const int m = static_cast<int>(R / d) + 1;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k) {
        const Vec3 q{(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d};
        if (norm(q) < R && q.z < bed.surface_height) pts.push_back(q);
      }
  std::sort(pts.begin(), pts.end(), [&](const Vec3& a, const Vec3& b) {
    return lsl ? std::fabs(a.x) > std::fabs(b.x) : std::fabs(a.x) < std::fabs(b.x);
  });
  // Sorted towards the band of large particles: the poles for LSL, the equator for SLS.
  const auto n_large = static_cast<std::size_t>(std::llround(phi * static_cast<double>(pts.size())));
  dem::Particles p;
  for (std::size_t k = 0; k < pts.size(); ++k)
    p.add(pts[k], 0.5 * d, 1000.0, k < n_large ? dem::kLarge : dem::kSmall);
  return p;
}
}  // namespace

TEST(SegregationIndex, PerfectBandsMatchTheGeometricLimit) {
  const double R = 0.035, d = 0.5e-3;  // lattice error O(d/R)
  for (double f : {0.1, 0.3, 0.5, 0.7}) {
    for (double phi : {0.5, 0.3}) {
      const auto bed = reduced::make_bed(R, f);
      const double lsl = dem::segregation_index(perfect_bands(R, f, phi, d, true), R);
      const double sls = dem::segregation_index(perfect_bands(R, f, phi, d, false), R);
      EXPECT_NEAR(lsl, reduced::perfect_segregation_index(bed, phi), 4 * d / R) << "f " << f << " phi " << phi;
      EXPECT_NEAR(sls, -reduced::perfect_segregation_index(bed, 1 - phi), 4 * d / R) << "f " << f << " phi " << phi;
    }
  }
  EXPECT_NEAR(reduced::perfect_segregation_index(reduced::make_bed(R, 0.5), 0.5), 0.41, 0.01);
}

TEST(SegregationIndex, MixedBedIsNearZeroAndSignsAreThePapers) {
  dem::Particles p;
  p.add({0.02, 0, 0}, 1e-3, 1000, dem::kLarge);   // large at the pole...
  p.add({0.0, 0, 0}, 1e-3, 1000, dem::kSmall);    // ...small at the equator: LSL, I > 0
  EXPECT_NEAR(dem::segregation_index(p, 0.04), 0.5, 1e-12);
  p.x[0] = 0.0;
  p.x[1] = -0.02;
  EXPECT_NEAR(dem::segregation_index(p, 0.04), -0.5, 1e-12);
}

TEST(AxialProfile, PlaneIntersectionIsExact) {
  // A small sphere (r = 1 mm) at x = 0 and a large one (r = 2 mm) at x = 1.5 mm.
  dem::Particles p;
  p.add({0, 0, 0}, 1e-3, 1000, dem::kSmall);
  p.add({1.5e-3, 0.01, 0}, 2e-3, 1000, dem::kLarge);
  const std::vector<double> planes{-1.5e-3, -0.5e-3, 0.5e-3, 0.9e-3, 2.0e-3, 3.4e-3, 3.6e-3};
  const auto prof = dem::axial_profile(p, planes);
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const double x = planes[k];
    const double as = std::max(0.0, 1e-6 - x * x) * std::numbers::pi;
    const double al = std::max(0.0, 4e-6 - (x - 1.5e-3) * (x - 1.5e-3)) * std::numbers::pi;
    if (as + al == 0) {
      EXPECT_TRUE(std::isnan(prof.c_small[k]));
      continue;
    }
    EXPECT_NEAR(prof.c_small[k], as / (as + al), 1e-12) << "x = " << x;
    EXPECT_NEAR(prof.c_large[k], al / (as + al), 1e-12) << "x = " << x;
    EXPECT_NEAR(prof.solid_area[k], as + al, 1e-18);
  }
}

TEST(AxialProfile, LatticeBedGivesTheBandProfile) {
  // Perfect LSL bands: pure small inside |x| < x*, pure large outside (away from the boundary).
  const double R = 0.035;
  const auto p = perfect_bands(R, 0.5, 0.5, 1e-3, true);
  const auto prof = dem::axial_profile(p, dem::uniform_planes(-R, R, 70));
  double x_star = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.species[i] == dem::kSmall) x_star = std::max(x_star, std::fabs(p.x[i]));
  for (std::size_t k = 0; k < prof.x.size(); ++k) {
    if (std::isnan(prof.c_large[k])) continue;
    if (std::fabs(prof.x[k]) < x_star - 1.5e-3) {
      EXPECT_EQ(prof.c_large[k], 0.0);
    }
    if (std::fabs(prof.x[k]) > x_star + 1.5e-3) {
      EXPECT_EQ(prof.c_large[k], 1.0);
    }
  }
}

TEST(FillingAndSurface, LooseBedHasTheCaseCountsAndTheFillFormulaInverts) {
  dem::Case c;
  c.radius = 0.035;
  const auto n = dem::bed_counts(c);
  EXPECT_NEAR(static_cast<double>(n.small), 3849, 40);  // bench/data/README.md: 3849 + 481
  EXPECT_NEAR(static_cast<double>(n.large), 481, 5);
  const auto bed = dem::fill_loose_bed(c, 3);
  std::size_t s = 0, l = 0;
  for (std::size_t i = 0; i < bed.size(); ++i) (bed.species[i] == dem::kLarge ? l : s)++;
  EXPECT_EQ(s, n.small);
  EXPECT_EQ(l, n.large);
  for (std::size_t i = 0; i < bed.size(); ++i) ASSERT_LT(norm(bed.position(i)) + bed.radius[i], c.radius);
  for (double f : {0.1, 0.3, 0.5, 0.7})
    EXPECT_NEAR(dem::fill_below(reduced::make_bed(0.035, f).surface_height, 0.035), f, 1e-9);
}

namespace {
// The largest overlap of two particles i < j with j >= from, over the smaller diameter (brute force).
double largest_relative_overlap(const dem::Particles& p, std::size_t from) {
  double worst = 0;
  for (std::size_t j = from; j < p.size(); ++j)
    for (std::size_t i = 0; i < j; ++i) {
      const double reach = p.radius[i] + p.radius[j];
      const double d = norm(p.position(i) - p.position(j));
      if (d < reach) worst = std::max(worst, (reach - d) / (2.0 * std::min(p.radius[i], p.radius[j])));
    }
  return worst;
}
}  // namespace

TEST(FillingAndSurface, PouringGivesTheOneStageBedWhereThatFits) {
  dem::Case c;
  c.radius = 0.035;
  std::ostringstream log;
  const dem::Particles a = dem::fill_loose_bed(c, 3);
  const dem::PouredBed b = dem::pour_loose_bed(c, 3, log);
  ASSERT_EQ(a.size(), b.bed.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.bed.x[i]);
    ASSERT_EQ(a.y[i], b.bed.y[i]);
    ASSERT_EQ(a.z[i], b.bed.z[i]);
    ASSERT_EQ(a.radius[i], b.bed.radius[i]);
    ASSERT_EQ(a.species[i], b.bed.species[i]);
  }
  EXPECT_EQ(b.stages, 1);
  EXPECT_EQ(b.description, "placed at once");
  EXPECT_EQ(log.str(), "");
}

TEST(FillingAndSurface, PouringPlacesAFillThatDoesNotFitAtOnce) {
  // The paper's highest fill, 60 %, with the 15 % surplus that is trimmed once settled: about
  // 2,200 blocks where some 1,700 fit at once at R = 3.5 cm.
  dem::Case c;
  c.radius = 0.035;
  c.fill = 0.6;
  c.trim_to_fill = true;
  c.contact.collision_time = 2e-4;
  c.dt_ratio = 10;
  EXPECT_THROW(dem::fill_loose_bed(c, 1), std::invalid_argument);
  std::ostringstream log;
  const dem::PouredBed poured = dem::pour_loose_bed(c, 1, log);
  const dem::Particles& bed = poured.bed;
  ASSERT_GE(poured.stages, 2);
  EXPECT_NE(log.str().find("poured the loose bed in stages of"), std::string::npos) << log.str();
  const auto n = dem::bed_counts(c);
  std::size_t small = 0, large = 0;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    (bed.species[i] == dem::kLarge ? large : small)++;
    // Inside, up to the press of the soft contact (10 x the collision time) against the wall:
    // the lower stages are taken at rest after one fall time, as settle()'s soft stage leaves a
    // bed (overlaps of up to about a fifth of a small diameter), and settle() stiffens it.
    ASSERT_LT(norm(bed.position(i)) + bed.radius[i], c.radius + 0.25 * c.small.diameter) << "particle " << i;
  }
  EXPECT_EQ(small, n.small);
  EXPECT_EQ(large, n.large);
  // Each stage goes in clear of the bed below it and of itself: no overlap involving its particles
  // (those of the stages below rest on each other with the soft contact's overlaps).
  EXPECT_EQ(largest_relative_overlap(bed, poured.last_stage_first), 0.0);
  for (std::size_t i = poured.last_stage_first; i < bed.size(); ++i)
    ASSERT_LT(norm(bed.position(i)) + bed.radius[i], c.radius);
}

namespace {
// A simple cubic lattice of spheres of diameter d inside the sphere R, centres at z < top (the
// layers at z = top − (k + ½) d); `half_layer` adds every other site of one more layer on top.
dem::Particles lattice_bed(double R, double d, double top, bool half_layer) {
  dem::Particles p;
  const int m = static_cast<int>(R / d) + 1;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = 0; k <= 2 * m; ++k) {
        const Vec3 q{(i + 0.5) * d, (j + 0.5) * d, top - (k - 0.5) * d};
        const bool extra = k == 0;
        if (extra && (!half_layer || (i + j) % 2 != 0)) continue;
        if (norm(q) + 0.5 * d < R) p.add(q, 0.5 * d, 1000.0, (i + j + k) % 2 ? dem::kSmall : dem::kLarge);
      }
  return p;
}
}  // namespace

TEST(FillingAndSurface, BulkSurfaceOfALatticeIsItsTopAndAHalfLayerRaisesItByHalf) {
  // Layers d apart: the solid of whole layers is the same whatever their phase, so the bulk
  // surface of a lattice bed is the top of its top layer, where the fitted surface (the tops of
  // the highest particles) lies too. Half a layer more on top raises the bulk surface by d/2
  // (to the column's count of the extra sites) and the fitted one by d.
  const double R = 0.035, d = 0.003, top = -0.006;
  const auto full = lattice_bed(R, d, top, false);
  const auto fs = dem::fit_free_surface(full, R);
  ASSERT_TRUE(fs.valid);
  EXPECT_NEAR(fs.z0, top, 1e-12);
  const auto b = dem::bulk_surface(full, fs, R);
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(b.z0, top, 1e-12);
  // φ_b: π/6 times the column's lattice sites over its area (|x| < R/4, |y| < ¼ half chord).
  const auto sites = [d](double half) { return 2.0 * std::floor(half / d + 0.5); };
  const double X = 0.25 * R, U = 0.25 * std::sqrt(R * R - top * top);
  EXPECT_NEAR(b.solid_fraction, std::numbers::pi / 6.0 * sites(X) * sites(U) * d * d / (4.0 * X * U), 1e-12);
  // The same from a reference surface half a diameter higher, whose window then cuts layers
  // through their middles (whole volumes binned by centre would put the surface d/2 off).
  dem::FreeSurface higher = fs;
  higher.z0 = top + 0.5 * d;
  const auto bh = dem::bulk_surface(full, higher, R);
  ASSERT_TRUE(bh.valid);
  EXPECT_NEAR(bh.z0, top, 1e-12);
  const auto half = lattice_bed(R, d, top, true);
  const auto hs = dem::fit_free_surface(half, R);
  EXPECT_NEAR(hs.z0, top + d, 1e-12);
  const auto hb = dem::bulk_surface(half, hs, R);
  ASSERT_TRUE(hb.valid);
  EXPECT_NEAR(hb.z0, top + 0.5 * d, 0.05 * d);
  EXPECT_NEAR(hb.shift, 0.5 * d, 0.05 * d);
  // Too shallow for the window (f ≈ 0.05): not valid, and z0 stays the fitted one.
  const auto shallow = lattice_bed(R, d, -0.026, false);
  const auto ss = dem::fit_free_surface(shallow, R);
  ASSERT_TRUE(ss.valid);
  const auto sb = dem::bulk_surface(shallow, ss, R);
  EXPECT_FALSE(sb.valid);
  EXPECT_EQ(sb.z0, ss.z0);
}

TEST(Corotation, SolidBodyRotationReadsOneAndAHalfSpeedBedReadsAHalf) {
  // The slip measure on a bed in exact solid-body rotation v = Ω x̂ × r: 1 for Ω = ω, ½ for
  // Ω = ω/2 (a bed slipping at half the wall's rate), for the whole bed and the outer layer.
  const double R = 0.035, omega = 1.5708, d = 0.003;
  for (const double share : {1.0, 0.5}) {
    auto p = perfect_bands(R, 0.3, 0.5, d, false);
    for (std::size_t i = 0; i < p.size(); ++i)
      p.set_velocity(i, cross(Vec3{share * omega, 0.0, 0.0}, p.position(i)));
    const auto fs = dem::fit_free_surface(p, R);
    ASSERT_TRUE(fs.valid);
    EXPECT_NEAR(dem::bed_corotation(p, fs, R, 0.004, omega), share, 1e-12);
    EXPECT_NEAR(dem::wall_corotation(p, fs, R, 0.004, omega), share, 1e-12);
  }
}

TEST(Corotation, SlipFlagReadsTheOuterLayerNotTheBed) {
  // A bed turning with the wall at its outer layer but creeping inside (the measured smooth and
  // rough walls: bed 0.76) does not slip; one whose outer layer turns at 0.4 of the wall's rate
  // does, whatever the inside does.
  const double R = 0.035, omega = 1.5708, d = 0.003, layer = 0.004;
  for (const auto& [outer, inner, slips] : {std::tuple{0.9, 0.76, false}, std::tuple{0.6, 0.76, false},
                                             std::tuple{0.4, 0.76, true}, std::tuple{0.4, 1.0, true}}) {
    auto p = perfect_bands(R, 0.3, 0.5, d, false);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double share = norm(p.position(i)) >= R - layer ? outer : inner;  // the outer layer
      p.set_velocity(i, cross(Vec3{share * omega, 0.0, 0.0}, p.position(i)));
    }
    const auto fs = dem::fit_free_surface(p, R);
    const double w = dem::wall_corotation(p, fs, R, layer, omega);
    EXPECT_NEAR(w, outer, 1e-12);
    EXPECT_EQ(dem::bed_slips(w), slips) << "outer " << outer << " inner " << inner;
  }
}

TEST(FlowSlumps, ContinuousFlowDoesNotSlumpAvalanchesDo) {
  // Continuous flow with noise; avalanches (the surface at rest between them) in 20 % of the
  // samples; exactly 10 % of them at rest (not more than a tenth: not slumping); no surface.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> steady, avalanches, tenth, none(50, NAN);
  for (int k = 0; k < 1000; ++k) {
    steady.push_back(0.1 + noise(rng));
    avalanches.push_back(k % 5 == 0 ? 0.005 : 0.1);
    tenth.push_back(k % 10 == 0 ? 0.0 : 0.1);
  }
  EXPECT_FALSE(dem::flow_slumps(steady));
  EXPECT_TRUE(dem::flow_slumps(avalanches));
  EXPECT_FALSE(dem::flow_slumps(tenth));
  tenth[1] = 0.0;  // one more at rest
  EXPECT_TRUE(dem::flow_slumps(tenth));
  EXPECT_FALSE(dem::flow_slumps(none));
  steady[3] = NAN;  // a sample without a surface is neither
  EXPECT_FALSE(dem::flow_slumps(steady));
}

TEST(CoreSegregation, ACoreOfSmallParticlesReadsTheAnalyticValue) {
  // Equal spheres on a fine lattice filling a cylinder of radius a along x (a bed seen in
  // cross-section), labelled small inside r < a/√2 (half the area) and large outside. Mean
  // distances from the axis: small (2/3)(a/√2), large (2/3) a (1 − 2^(-3/2)) / (1/2), all (2/3) a,
  // so the measure is 0.5858. Large inside: its negative. Labels at random: 0.
  const double a = 0.02, d = 0.4e-3;
  std::mt19937_64 rng(4);
  std::bernoulli_distribution coin(0.5);
  dem::Particles core, inverted, mixed;
  for (double y = -a; y <= a; y += d)
    for (double z = -a; z <= a; z += d)
      for (double x = -0.01; x <= 0.01; x += 4 * d) {
        const double r = std::hypot(y, z);
        if (r > a) continue;
        const bool inner = r < a / std::sqrt(2.0);
        core.add({x, y, z}, 0.1e-3, 1308.0, inner ? dem::kSmall : dem::kLarge);
        inverted.add({x, y, z}, 0.1e-3, 1308.0, inner ? dem::kLarge : dem::kSmall);
        mixed.add({x, y, z}, 0.1e-3, 1308.0, coin(rng) ? dem::kLarge : dem::kSmall);
      }
  const double small_mean = 2.0 / 3.0 * a / std::sqrt(2.0);
  const double large_mean = 2.0 / 3.0 * a * (1.0 - std::pow(2.0, -1.5)) / 0.5;
  const double expected = (large_mean - small_mean) / (2.0 / 3.0 * a);
  EXPECT_NEAR(expected, 0.5858, 1e-4);
  EXPECT_NEAR(dem::core_segregation(core), expected, 0.01);
  EXPECT_NEAR(dem::core_segregation(inverted), -expected, 0.01);
  EXPECT_NEAR(dem::core_segregation(mixed), 0.0, 0.01);
  // Large spheres twice the small ones' radius (8× the volume, overlaps do not matter here):
  // the same species means, but the mean of all is volume-weighted, (m_s + 8 m_l)/9 with equal
  // numbers of the two on equal areas, so the measure is (m_l − m_s) / that = 0.4771.
  dem::Particles sized;
  for (std::size_t i = 0; i < core.size(); ++i)
    sized.add(core.position(i), core.species[i] == dem::kLarge ? 0.2e-3 : 0.1e-3, 1308.0, core.species[i]);
  EXPECT_NEAR(dem::core_segregation(sized), (large_mean - small_mean) / ((small_mean + 8 * large_mean) / 9), 0.01);
  // Shifting the bed leaves it unchanged (distances are from the bed's own centroid).
  dem::Particles moved = core;
  for (std::size_t i = 0; i < moved.size(); ++i) moved.set_position(i, moved.position(i) + Vec3{0.0, 0.01, -0.03});
  EXPECT_NEAR(dem::core_segregation(moved), dem::core_segregation(core), 1e-9);
}

TEST(SettledTest, ConstantWithNoiseIsSettledARampIsNot) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> t, flat, ramp;
  for (int k = 0; k < 2000; ++k) {
    t.push_back(0.05 * k);
    flat.push_back(-0.2 + noise(rng));
    ramp.push_back(-0.2 + 0.002 * t.back() + noise(rng));
  }
  const auto a = dem::settled_test(t, flat, 50.0), b = dem::settled_test(t, ramp, 50.0);
  EXPECT_TRUE(a.settled);
  EXPECT_NEAR(a.i_inf, -0.2, 3 * a.i_inf_error + 1e-3);
  EXPECT_FALSE(b.settled);  // I rose by 0.1 over the window, fluctuation 0.01 + 0.1/√12
}

TEST(SettledTest, ASeriesShorterThanTwoWindowsIsNeverSettled) {
  // 60 s of a noisy plateau: its last 50 s would pass, but 60 s cannot show that I has stopped
  // moving (the paper's patterns take hundreds of seconds). The statistics come from the last
  // half.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> t, flat;
  for (int k = 0; k < 1200; ++k) {
    t.push_back(0.05 * (k + 1));
    flat.push_back(-0.2 + noise(rng));
  }
  const auto s = dem::settled_test(t, flat, 50.0);
  EXPECT_FALSE(s.long_enough);
  EXPECT_FALSE(s.settled);
  EXPECT_DOUBLE_EQ(s.window, 30.0);
  EXPECT_NEAR(s.i_inf, -0.2, 3 * s.i_inf_error + 1e-3);
  t.push_back(t.back() + 0.05);  // one sample short of 2 W is still short; 2 W is enough
  flat.push_back(-0.2);
  while (t.back() < 100.0 - 1e-9) {
    t.push_back(t.back() + 0.05);
    flat.push_back(-0.2 + noise(rng));
  }
  EXPECT_TRUE(dem::settled_test(t, flat, 50.0).long_enough);
  t.erase(t.begin());
  flat.erase(flat.begin());
  EXPECT_FALSE(dem::settled_test(t, flat, 50.0).long_enough);
}

TEST(SettledTest, ATurningPointIsNotSettled) {
  // I dips to −0.1 mid-window and recovers (the SLS → LSL reversal): the window's ends agree,
  // so only the thirds criterion can refuse it.
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> t, dip;
  for (int k = 0; k < 2000; ++k) {
    t.push_back(0.05 * k);
    dip.push_back(-0.1 * std::exp(-std::pow((t.back() - 75.0) / 10.0, 2)) + noise(rng));
  }
  const auto d = dem::settled_test(t, dip, 50.0);
  EXPECT_LT(std::fabs(d.change), 2.0 * d.fluctuation);  // the old test alone would say settled
  EXPECT_FALSE(d.settled);
}
