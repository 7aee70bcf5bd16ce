// The tumbler scene in motion, at the CI tier (R = 2.5 cm, Δt_c = 5·10⁻⁴ s, Δt = Δt_c/20, a
// softer contact than the paper's; the long tier, scene_run_paper_test, runs the paper's
// Δt_c = 10⁻⁴ s and Δt = Δt_c/50): filling reaches the
// requested fill, the energy budget closes at the order the integrator allows, and a short run of
// about 1600 particles flows continuously and segregates radially.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unistd.h>
#include <fstream>
#include <filesystem>
#include <cstdio>
#include <tuple>
#include <sstream>

#include "dem/analysis/analysis.hpp"
#include "dem/tumbler/filling.hpp"
#include "dem/tumbler/run.hpp"
#include "dem/tumbler/scene.hpp"

namespace {

// The long tier (TUMBLER_PAPER_TIER) runs the same tests with the paper's contact.
#ifdef TUMBLER_PAPER_TIER
constexpr double kCollisionTime = 1e-4, kRatio = 50.0;
#else
constexpr double kCollisionTime = 5e-4, kRatio = 20.0;
#endif

dem::Case ci_case(dem::WallKind wall, double dt_ratio = kRatio) {
  dem::Case c;
  c.name = "ci";
  c.radius = 0.025;
  c.fill = 0.30;
  c.wall = wall;
  c.wall_particle_diameter = 2e-3;
  c.contact.collision_time = kCollisionTime;
  c.dt_ratio = dt_ratio;
  c.settle_time = 0.5;
  return c;
}

dem::Simulation settled(const dem::Case& c) {
  auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 11));
  dem::settle(sim, c);
  return sim;
}

// Bit identity of two ends of a run: positions, velocities and spins, particle by particle.
::testing::AssertionResult same_state(const dem::Particles& a, const dem::Particles& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " against " << b.size() << " particles";
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.z[i] != b.z[i] || a.vx[i] != b.vx[i] ||
        a.vy[i] != b.vy[i] || a.vz[i] != b.vz[i] || a.wy[i] != b.wy[i])
      return ::testing::AssertionFailure() << "particle " << i << " differs";
  return ::testing::AssertionSuccess();
}

}  // namespace

// Counts sized by a packing fraction of 0.6: the CI tier's bed reaches the fill within ±0.03
// (random packings of this mixture settle at 0.58–0.64, ±5 % of f). With the paper's contact
// the same counts fill 0.333 (docs/tumbler-scene.md): there, cases trim (the next test).
#ifndef TUMBLER_PAPER_TIER
TEST(TumblerScene, SettledBedFromCountsReachesTheRequestedFill) {
  for (auto wall : {dem::WallKind::smooth, dem::WallKind::rough}) {
    const auto c = ci_case(wall);
    const auto sim = settled(c);
    const auto s = dem::fit_free_surface(sim.particles(), c.radius);
    ASSERT_TRUE(s.valid);
    EXPECT_LT(std::fabs(s.angle_deg), 3.0);  // at rest the surface is level
    const double fill = dem::fill_below(s.z0, c.radius);
    const auto b = dem::bulk_surface(sim.particles(), s, c.radius);
    ASSERT_TRUE(b.valid);
    std::printf("fill %.4f; the bulk surface %.2f mm below (phi_b %.3f)\n", fill, 1e3 * b.shift, b.solid_fraction);
    EXPECT_NEAR(fill, c.fill, 0.03);
    EXPECT_LT(sim.kinetic_energy(), 1e-9);
  }
}
#endif

// particles.trim_to_fill: a 15 % surplus settled, its top removed, settled again. The fill is
// then the case's to within ±0.01 (one large particle moves it by 0.001 here, and the bed
// settles a little once its top has gone), with the species' volumes still equal to ±1 %.
TEST(TumblerScene, TrimmedBedReachesTheRequestedFill) {
  for (auto wall : {dem::WallKind::smooth, dem::WallKind::rough}) {
    auto c = ci_case(wall);
    c.trim_to_fill = true;
    const auto sim = settled(c);
    auto t = dem::trim_to_fill(sim.particles(), c);
    EXPECT_GT(t.fill_before, c.fill + 0.02);  // the surplus overfills
    auto trimmed = dem::build_scene(c, std::move(t.bed));
    dem::resettle(trimmed, c);
    const auto& p = trimmed.particles();
    const auto s = dem::fit_free_surface(p, c.radius);
    ASSERT_TRUE(s.valid);
    EXPECT_LT(std::fabs(s.angle_deg), 3.0);
    const double fill = dem::fill_below(s.z0, c.radius);
    const auto b = dem::bulk_surface(p, s, c.radius);
    ASSERT_TRUE(b.valid);
    double v[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.fixed(i)) v[p.species[i] == dem::kLarge ? 1 : 0] += std::pow(p.radius[i], 3);
    std::printf("trimmed: %zu small + %zu large removed, fill %.4f -> %.4f, after settling again %.4f (bulk surface "
                "%.2f mm below); small volume share %.4f\n",
                t.small_removed, t.large_removed, t.fill_before, t.fill_after, fill, 1e3 * b.shift, v[0] / (v[0] + v[1]));
    EXPECT_NEAR(fill, c.fill, 0.01);
    EXPECT_NEAR(v[0] / (v[0] + v[1]), 0.5, 0.01);
    EXPECT_LT(trimmed.kinetic_energy(), 1e-9);
  }
}

TEST(TumblerScene, TrimmingABedThatDoesNotOverfillNamesThePackingFraction) {
  auto c = ci_case(dem::WallKind::smooth);
  c.trim_to_fill = true;
  c.packing_fraction = 0.3;  // the counts fill about half of the 0.3 asked
  const auto sim = settled(c);
  try {
    dem::trim_to_fill(sim.particles(), c);
    ADD_FAILURE() << "an underfilled bed was trimmed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("raise particles.packing_fraction = 0.3 (allowed [0.3, 0.74])"),
              std::string::npos)
        << e.what();
  }
}

namespace {
// Rotates for `seconds` and returns the largest |E − E0 − (W − D)| / W after the first 0.2 s.
double budget_residual(const dem::Case& c, double seconds) {
  auto sim = settled(c);
  dem::start_rotation(sim, c);
  sim.set_energy_tracking(true);
  const double e0 = sim.mechanical_energy();
  double worst = 0.0;
  const auto steps = static_cast<long>(seconds / c.dt());
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (k % 200 != 0 || static_cast<double>(k) * c.dt() < 0.2) continue;
    const auto& L = sim.energy_ledger();
    const double res = (sim.mechanical_energy() - e0 - L.wall_work + L.dissipation()) / L.wall_work;
    worst = std::max(worst, std::fabs(res));
  }
  return worst;
}
}  // namespace

TEST(TumblerScene, EnergyBudgetClosesAtFirstOrderInTheTimeStep) {
  // Work and dissipation are summed with the half-step velocities the forces see, which lag the
  // impulse they weigh by Δt/2: the budget closes to O(Δt/Δt_c) (measured 3–4 h); stated
  // tolerance 5h, and halving Δt must halve the residual.
  const auto coarse = ci_case(dem::WallKind::smooth, kRatio), fine = ci_case(dem::WallKind::smooth, 2 * kRatio);
  const double r20 = budget_residual(coarse, 0.8), r40 = budget_residual(fine, 0.8);
  EXPECT_LT(r20, 5.0 / kRatio);
  EXPECT_LT(r40, 5.0 / (2 * kRatio));
  EXPECT_GT(r40 / r20, 0.3) << r20 << " " << r40;
  EXPECT_LT(r40 / r20, 0.7) << r20 << " " << r40;
}

TEST(TumblerScene, ShortRunFlowsContinuouslyAndSegregatesRadially) {
  const auto c = ci_case(dem::WallKind::rough);
  auto sim = settled(c);
  // The settled bed is still mixed: the measure reads below its threshold there. (The older
  // surface share reads 1.57 on this bed, above its threshold of 1.3: biased by size.)
  const double mixed = dem::core_segregation(sim.particles());
  EXPECT_LT(std::fabs(mixed), 0.5 * dem::kRadialThreshold);
  std::printf("radial segregation (core) of the settled, mixed bed: %.3f\n", mixed);
  dem::start_rotation(sim, c);
  const auto steps = static_cast<long>(4.0 / c.dt());
  double radial = 0, speed_min = INFINITY, speed_sum = 0, layer_sum = 0;
  int n_late = 0, n_flow = 0;
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (k % 400 != 0 || static_cast<double>(k) * c.dt() < 1.0) continue;  // after a quarter turn
    const auto s = dem::fit_free_surface(sim.particles(), c.radius);
    const double u = dem::surface_velocity(sim.particles(), s, c.large.diameter);
    speed_min = std::min(speed_min, u);
    speed_sum += u;
    layer_sum += dem::flowing_layer_thickness(sim.particles(), s, 0.5 * c.large.diameter);
    ++n_flow;
    if (static_cast<double>(k) * c.dt() >= 3.0) {
      radial += dem::core_segregation(sim.particles());
      ++n_late;
    }
  }
  // Continuous flow: the surface never stops (slumping would bring it to rest between
  // avalanches), and there is a flowing layer a few particles deep.
  EXPECT_GT(speed_min, 0.2 * speed_sum / n_flow);
  EXPECT_GT(layer_sum / n_flow, c.small.diameter);
  EXPECT_LT(layer_sum / n_flow, 0.5 * c.radius);
  // Radial segregation: the small particles form the core over the last second.
  EXPECT_GT(radial / n_late, dem::kRadialThreshold);
  std::printf("radial segregation (core) over 3-4 s of rotation: %.3f\n", radial / n_late);
}

TEST(TumblerScene, AMonitorStopsTheRunWithADiagnosticAndKeepsTheLastGoodCheckpoint) {
  // Right after the first checkpoint (at the start of rotation) one particle gets a NaN
  // velocity, or is sent outward 4R in one step: the monitors must stop the run, name what they
  // saw and the last good checkpoint, and leave the run file marked unfinished; --resume from
  // that checkpoint (without the sabotage) then runs to the end. The escape is through a rough
  // wall, which holds nothing beyond its particles: a smooth wall pushes a particle back from
  // wherever it is (with the paper's contact, a particle sent at 1000 m/s came back before the
  // next sample and the run ended normally).
  const auto dir = std::filesystem::temp_directory_path() / ("tumbler-monitor-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  using Sabotage = dem::RunOptions::Sabotage;
  for (const auto& [sabotage, says, wall] :
       {std::tuple{Sabotage::non_finite_velocity, "non-finite", dem::WallKind::smooth},
        std::tuple{Sabotage::kick_outward, "outside the tumbler", dem::WallKind::rough}}) {
    auto c = ci_case(wall);
    c.settle_time = 0.1;
    c.duration = 0.2;
    c.pictures = false;
    const std::string case_path = (dir / "case.toml").string();
    std::ofstream(case_path) << dem::to_toml(c);
    dem::RunOptions o;
    o.case_path = case_path;
    o.output = (dir / "run.h5").string();
    o.progress = false;
    o.pictures = false;
    o.force = true;
    o.sabotage = sabotage;
    std::ostringstream log;
    try {
      dem::run_case(o, log);
      ADD_FAILURE() << "the sabotaged run ended normally (" << says << ")";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(says), std::string::npos) << msg;
      EXPECT_NE(msg.find("the last good checkpoint is " + o.output + ".ckpt"), std::string::npos) << msg;
    }
    EXPECT_TRUE(std::filesystem::exists(o.output + ".ckpt"));
    EXPECT_TRUE(std::filesystem::exists(o.output + ".partial"));
    EXPECT_FALSE(std::filesystem::exists(o.output));
    o.sabotage = Sabotage::none;
    o.force = false;
    o.resume = true;
    EXPECT_NO_THROW(dem::run_case(o, log)) << log.str();
    EXPECT_TRUE(std::filesystem::exists(o.output));
  }
  std::filesystem::remove_all(dir);
}

TEST(TumblerScene, TrajectoryIsBitIdenticalOnOneAndTwoThreads) {
  // The force sums run in fixed lanes (dem/engine/simulation.hpp), so the thread count cannot
  // change the order of any floating-point sum.
  auto c = ci_case(dem::WallKind::rough);
  std::vector<dem::Particles> ends;
  for (int threads : {1, 2}) {
    c.threads = threads;
    auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 5));
    sim.run(3000);  // the loose bed falls and packs: many contacts open and close
    ends.push_back(sim.particles());
  }
  EXPECT_TRUE(same_state(ends[0], ends[1]));
}

TEST(TumblerScene, TrajectoryIsBitIdenticalWithAndWithoutPrefetch) {
  // The pair loop's prefetch of the pairs ahead (from Simulation::kPrefetchFrom particles on)
  // only warms the caches: it must leave every bit as it was, on both walls.
  for (auto wall : {dem::WallKind::smooth, dem::WallKind::rough}) {
    auto c = ci_case(wall);
    std::vector<dem::Particles> ends;
    for (std::size_t from : {std::size_t{0}, SIZE_MAX}) {
      auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 5));
      sim.set_prefetch_from(from);
      sim.run(3000);
      ends.push_back(sim.particles());
    }
    EXPECT_TRUE(same_state(ends[0], ends[1])) << (wall == dem::WallKind::smooth ? "smooth" : "rough");
  }
}

TEST(TumblerScene, TrajectoryIsBitIdenticalWithAndWithoutTheFusedIntegration) {
  // The fused pass (both half kicks and the drift in one loop) must do per particle what the
  // separate loops do, in the same order, on both walls (the rough wall's chunks holding wall
  // particles take the separate loops either way).
  for (auto wall : {dem::WallKind::smooth, dem::WallKind::rough}) {
    auto c = ci_case(wall);
    std::vector<dem::Particles> ends;
    for (bool fused : {true, false}) {
      auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 5));
      sim.set_fused_integration(fused);
      sim.run(3000);
      ends.push_back(sim.particles());
    }
    EXPECT_TRUE(same_state(ends[0], ends[1])) << (wall == dem::WallKind::smooth ? "smooth" : "rough");
  }
}

TEST(TumblerScene, TrajectoryIsBitIdenticalForAnySkin) {
  // The skin changes only which non-touching pairs are listed and when the list is rebuilt; the
  // lanes split the particles, not the list, so no floating-point sum may change (a split at
  // half the pair list instead fails this on both walls).
  for (auto wall : {dem::WallKind::smooth, dem::WallKind::rough}) {
    auto c = ci_case(wall);
    std::vector<dem::Particles> ends;
    std::vector<std::uint64_t> rebuilds;
    for (double skin : {0.1e-3, 0.8e-3}) {
      c.skin = skin;
      auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 5));
      sim.run(3000);
      ends.push_back(sim.particles());
      rebuilds.push_back(sim.rebuilds());
    }
    EXPECT_GT(rebuilds[0], 2 * rebuilds[1]);  // the two lists really differ
    EXPECT_TRUE(same_state(ends[0], ends[1])) << (wall == dem::WallKind::smooth ? "smooth" : "rough");
  }
}

TEST(TumblerScene, TrajectoryIsBitIdenticalForAnyNearSkin) {
  // The force loop reads only each lane's near list (dem/engine/simulation.hpp); a pair left out
  // must stay apart until the next near build (else the trajectory changes), and a pair that holds
  // a history must stay in (else its spring energy is dropped at another step: the ledger changes).
  // A near skin of 2 % of the skin is built many times more often than one equal to the skin. A
  // near check that trips at 4.5 near skins instead of 0.45 fails the trajectory on both walls;
  // held histories left out fail the ledger.
  for (auto wall : {dem::WallKind::smooth, dem::WallKind::rough}) {
    auto c = ci_case(wall);
    c.skin = 0.8e-3;
    std::vector<dem::Particles> ends;
    std::vector<dem::EnergyLedger> ledgers;
    std::vector<std::uint64_t> builds;
    for (const double share : {1.0, 0.02}) {
      for (const int threads : {1, 2}) {
        c.threads = threads;
        auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 5));
        sim.set_near_skin_share(share);
        sim.set_energy_tracking(true);
        sim.run(static_cast<std::uint64_t>(std::llround(0.075 / c.dt())));  // 3000 steps at the CI tier
        ends.push_back(sim.particles());
        ledgers.push_back(sim.energy_ledger());
        builds.push_back(sim.near_builds());
      }
    }
    EXPECT_GT(builds[2], 5 * builds[0]);  // the near lists really differ
    const char* name = wall == dem::WallKind::smooth ? "smooth" : "rough";
    EXPECT_GT(ledgers[0].spring_lost, 0.0) << name;
    for (std::size_t k = 1; k < ends.size(); ++k) {
      EXPECT_TRUE(same_state(ends[0], ends[k])) << name << " run " << k;
      EXPECT_EQ(ledgers[0].spring_lost, ledgers[k].spring_lost) << name << " run " << k;
      EXPECT_EQ(ledgers[0].dashpot, ledgers[k].dashpot) << name << " run " << k;
      EXPECT_EQ(ledgers[0].friction, ledgers[k].friction) << name << " run " << k;
      EXPECT_EQ(ledgers[0].wall_work, ledgers[k].wall_work) << name << " run " << k;
    }
  }
}

TEST(TumblerScene, ResortedTrajectoryIsBitIdenticalOnOneAndTwoThreadsAndForAnySkin) {
  // Re-sorts at fixed step counts, by a key of positions and radii only: the schedule and the
  // permutation are the same whatever the skin or thread count.
  auto c = ci_case(dem::WallKind::rough);
  struct Setup {
    int threads;
    double skin;
  };
  std::vector<dem::Particles> ends;
  std::vector<std::vector<std::uint32_t>> ids;
  for (const Setup s : {Setup{1, 0.1e-3}, Setup{2, 0.1e-3}, Setup{1, 0.8e-3}, Setup{2, 0.8e-3}}) {
    c.threads = s.threads;
    c.skin = s.skin;
    auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 5));
    sim.set_resort_every(500);
    sim.run(3000);
    EXPECT_EQ(sim.resorts(), 6u);
    ends.push_back(sim.particles());
    ids.push_back(sim.ids());
  }
  std::size_t moved = 0;
  for (std::size_t k = 0; k < ids[0].size(); ++k) moved += ids[0][k] != k ? 1 : 0;
  std::size_t free = 0;
  for (std::size_t i = 0; i < ends[0].size(); ++i) free += ends[0].fixed(i) ? 0 : 1;
  EXPECT_GT(moved, free / 2);  // the order really changed (fixed particles keep their slots)
  for (std::size_t r = 1; r < ends.size(); ++r) {
    ASSERT_EQ(ids[0], ids[r]) << r;
    EXPECT_TRUE(same_state(ends[0], ends[r])) << "setup " << r;
  }
}

TEST(TumblerScene, ResumeBetweenResortsIsBitIdentical) {
  auto c = ci_case(dem::WallKind::smooth);
  auto a = dem::build_scene(c, dem::fill_loose_bed(c, 5));
  a.set_resort_every(500);
  a.run(1300);
  std::stringstream ckpt;
  a.save(ckpt);
  a.run(1000);
  dem::Simulation b(dem::Particles{}, c.contact, dem::settings_of(c));
  b.load(ckpt);
  b.run(1000);
  ASSERT_EQ(a.ids(), b.ids());
  EXPECT_TRUE(same_state(a.particles(), b.particles()));
}

TEST(TumblerScene, ResortBalancesTheLanesContacts) {
  // Each re-sort moves the lanes' split to halve the touching contacts; the median free particle
  // leaves lane 0 about 6 % more on the scaled scenes (docs/performance.md).
  for (auto wall : {dem::WallKind::smooth, dem::WallKind::rough}) {
    auto c = ci_case(wall);
    auto sim = dem::build_scene(c, dem::fill_loose_bed(c, 5));
    // 0.3 s: the loose bed has landed (at 0.1 s, with the paper's contact, it held 0.8 contacts
    // a particle, and one particle's contacts were 1 % of them).
    const auto every = static_cast<std::uint64_t>(std::llround(0.3 / c.dt()));
    sim.set_resort_every(every);
    sim.run(every + 1);  // one step after the re-sort: the contacts it balanced
    const auto lanes = sim.lane_loads();
    const double a = static_cast<double>(lanes[0].contacts), b = static_cast<double>(lanes[1].contacts);
    std::printf("lane contacts %.0f / %.0f of %zu particles\n", a, b, sim.particles().size());
    EXPECT_GT(a + b, 1000.0);
    EXPECT_LT(std::fabs(a - b), 0.01 * (a + b)) << a << " / " << b;
  }
}
