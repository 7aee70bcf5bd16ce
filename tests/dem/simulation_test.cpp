// The integrator and the bookkeeping around the contact law: histories across neighbour-list
// rebuilds and after contacts open, fixed particles, the measured order of velocity Verlet.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>

#include "dem/engine/simulation.hpp"

using dem::Vec3;

namespace {

// A sticky oblique impact of a spinning sphere on a flat wall and on a second sphere.
dem::Simulation oblique_scene(double skin) {
  dem::Particles p;
  p.add({0, 0, 1.0008e-3}, 1e-3, 1308.0);
  p.set_velocity(0, {0.0, 0.3, -0.2});
  p.set_spin(0, {40.0, 10.0, 0.0});
  p.add({0.0, 1.5e-3, 3.5e-3}, 1e-3, 1308.0);
  p.set_velocity(1, {0.0, 0.0, -0.25});
  dem::ContactParameters c;
  dem::SimulationSettings s;
  s.dt = c.collision_time / 50.0;
  s.gravity = {0, 0, -9.81};
  s.skin = skin;
  dem::Simulation sim(std::move(p), c, s);
  sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {}, 0.7});
  return sim;
}

}  // namespace

TEST(Simulation, HistorySurvivesNeighbourListRebuilds) {
  // Skin 0 rebuilds at nearly every step, a wide skin almost never: with histories carried by
  // pair identity and forces summed in a canonical order, both trajectories are bit-identical.
  auto a = oblique_scene(0.0), b = oblique_scene(5e-3);
  for (int k = 0; k < 3000; ++k) {
    a.step();
    b.step();
  }
  EXPECT_GT(a.rebuilds(), 1000u);
  EXPECT_LT(b.rebuilds(), 10u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.particles().x[i], b.particles().x[i]);
    EXPECT_EQ(a.particles().z[i], b.particles().z[i]);
    EXPECT_EQ(a.particles().wx[i], b.particles().wx[i]);
  }
}

TEST(Simulation, EnergyTrackingChangesNoTrajectory) {
  // output.energy_budget = false switches the ledger off to save time: the trajectory must be the
  // same to the last bit (the ledger only reads the contact quantities).
  auto a = oblique_scene(2e-4), b = oblique_scene(2e-4);
  a.set_energy_tracking(true);
  b.set_energy_tracking(false);
  for (int k = 0; k < 3000; ++k) {
    a.step();
    b.step();
  }
  EXPECT_GT(a.energy_ledger().dashpot, 0.0);
  EXPECT_EQ(b.energy_ledger().dashpot, 0.0);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.particles().x[i], b.particles().x[i]);
    EXPECT_EQ(a.particles().y[i], b.particles().y[i]);
    EXPECT_EQ(a.particles().z[i], b.particles().z[i]);
    EXPECT_EQ(a.particles().wx[i], b.particles().wx[i]);
  }
}

TEST(Simulation, HistoryIsDroppedWhenTheContactOpens) {
  // Two identical oblique wall impacts in sequence on one Simulation: the second must not
  // remember the first (the same result to the last bit).
  dem::Particles p;
  p.add({0, 0, 1.0001e-3}, 1e-3, 1308.0);
  dem::ContactParameters c;
  dem::SimulationSettings s;
  s.dt = c.collision_time / 50.0;
  s.gravity = {};
  s.skin = 1e-3;
  dem::Simulation sim(std::move(p), c, s);
  sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {}, 0.7});
  auto impact = [&] {
    sim.particles().set_position(0, {0, 0, 1.0001e-3});
    sim.particles().set_velocity(0, {0, 0.05, -0.2});
    sim.particles().set_spin(0, {0, 0, 0});
    sim.compute_forces();
    for (int k = 0; k < 400; ++k) sim.step();
    return sim.particles().velocity(0);
  };
  const Vec3 first = impact(), second = impact();
  EXPECT_GT(first.z, 0.0);  // it bounced
  EXPECT_EQ(first.y, second.y);
  EXPECT_EQ(first.z, second.z);
}

namespace {

// A sliding contact is pulled apart while its spring is stretched (a collision that ends by
// itself ends with ζ = 0, which would hide a history that is kept), and then set up again: the
// second slide must not remember the first, to the last bit. place(gap) sets particle i sliding
// at `gap` from contact and computes the forces; the first separation matters as well, since
// compute_forces() advances a spring by one step.
void expect_second_slide_forgets_the_first(dem::Simulation& sim, const std::function<void(double)>& place,
                                           std::size_t i) {
  auto slide = [&] {
    place(-1e-5);
    for (int k = 0; k < 20; ++k) sim.step();
    EXPECT_EQ(sim.contact_count(), 1u);
    return std::pair{sim.particles().velocity(i), sim.particles().spin(i)};
  };
  auto separate = [&] {
    place(3e-4);  // 0.3 mm apart, within the skin: the contact stays listed
    EXPECT_EQ(sim.contact_count(), 0u);
  };
  separate();
  const auto first = slide();
  separate();
  const auto second = slide();
  EXPECT_GT(norm2(first.second), 0.0);  // friction spun it
  EXPECT_EQ(first.first.x, second.first.x);
  EXPECT_EQ(first.first.y, second.first.y);
  EXPECT_EQ(first.second.x, second.second.x);
  EXPECT_EQ(first.second.z, second.second.z);
}

dem::Simulation sliding_scene(dem::Particles p) {
  dem::ContactParameters c;
  dem::SimulationSettings s;
  s.dt = c.collision_time / 50.0;
  s.gravity = {};
  s.skin = 1e-3;
  return dem::Simulation(std::move(p), c, s);
}

// Two 1 mm spheres 10 µm into each other along x.
dem::Particles touching_pair() {
  dem::Particles p;
  p.add({0, 0, 0}, 1e-3, 1308.0);
  p.add({2e-3 - 1e-5, 0, 0}, 1e-3, 1308.0);
  return p;
}

}  // namespace

TEST(Simulation, PairHistoryIsDroppedWhenTheContactOpens) {
  // The pair keeps its slot in the pair list throughout (no rebuild), so only the force loop
  // can drop its history.
  dem::Simulation sim = sliding_scene(touching_pair());
  expect_second_slide_forgets_the_first(sim, [&](double gap) {
    sim.particles().set_position(0, {0, 0, 0});
    sim.particles().set_position(1, {2e-3 + gap, 0, 0});
    sim.particles().set_velocity(0, {0, 0, 0});
    sim.particles().set_velocity(1, {0, 0.1, 0});
    for (std::size_t i = 0; i < 2; ++i) sim.particles().set_spin(i, {0, 0, 0});
    sim.compute_forces();
  }, 1);
  EXPECT_EQ(sim.rebuilds(), 1u);
}

TEST(Simulation, HistoriesSurviveANewNearSkinOrContactLaw) {
  // While the near lists are valid they hold their pairs' histories: a new near skin or contact
  // law, which has the lists built again, must hand the histories back first.
  auto sliding_pair = [] {
    dem::Particles p = touching_pair();
    p.set_velocity(1, {0, 0.1, 0});
    return sliding_scene(std::move(p));
  };
  auto a = sliding_pair(), b = sliding_pair(), c = sliding_pair(), d = sliding_pair();
  for (int k = 0; k < 20; ++k) {
    for (auto* sim : {&a, &b, &c, &d}) sim->step();
  }
  ASSERT_EQ(a.contact_count(), 1u);
  // The near skin changes no bit (build_near): b goes on exactly as a.
  b.set_near_skin_share(0.5);
  // The same law again is what compute_forces() alone does (it moves the spring on by a step).
  c.set_contact(c.law().parameters(), c.settings().dt);
  d.compute_forces();
  ASSERT_GT(std::abs(d.particles().tz[1]), 0.0);
  EXPECT_EQ(c.particles().tz[1], d.particles().tz[1]);
  for (int k = 0; k < 20; ++k) {
    for (auto* sim : {&a, &b, &c, &d}) sim->step();
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.particles().vy[i], b.particles().vy[i]);
    EXPECT_EQ(a.particles().wz[i], b.particles().wz[i]);
    EXPECT_EQ(c.particles().vy[i], d.particles().vy[i]);
    EXPECT_EQ(c.particles().wz[i], d.particles().wz[i]);
  }
}

TEST(Simulation, SphereWallHistoryIsDroppedWhenTheContactOpens) {
  // Against the inside of a rotating sphere (the SIMD wall loop).
  dem::Particles p;
  p.add({0, 0, -0.019 - 1e-5}, 1e-3, 1308.0);
  dem::Simulation sim = sliding_scene(std::move(p));
  sim.add_wall(dem::SphereWall{{0, 0, 0}, 0.02, 1.5, 0.7});
  expect_second_slide_forgets_the_first(sim, [&](double gap) {
    sim.particles().set_position(0, {0, 0, -0.019 + gap});
    sim.particles().set_velocity(0, {0, 0.1, 0});
    sim.particles().set_spin(0, {0, 0, 0});
    sim.compute_forces();
  }, 0);
}

TEST(Simulation, FlatWallHistoryIsDroppedWhenTheContactOpens) {
  // The generic wall path (HistoryIsDroppedWhenTheContactOpens above ends its impacts with ζ = 0,
  // so it passes even when the history is kept).
  dem::Particles p;
  p.add({0, 0, 1e-3 - 1e-5}, 1e-3, 1308.0);
  dem::Simulation sim = sliding_scene(std::move(p));
  sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {}, 0.7});
  expect_second_slide_forgets_the_first(sim, [&](double gap) {
    sim.particles().set_position(0, {0, 0, 1e-3 + gap});
    sim.particles().set_velocity(0, {0, 0.1, 0});
    sim.particles().set_spin(0, {0, 0, 0});
    sim.compute_forces();
  }, 0);
}

TEST(Simulation, NearListsKeepAPairThatHoldsAHistoryUntilItsSpringIsDropped) {
  // A sliding contact pulled apart by 40 µm in one step, past a near skin of 20 µm: the pair
  // must stay in the near list so that the step it opens drops its spring energy into the
  // ledger, as without near lists (left out, its ½ k_s |ζ|² would never be counted).
  std::vector<double> lost;
  for (const double share : {1.0, 0.02}) {
    dem::Particles p;
    p.add({0, 0, 0}, 1e-3, 1308.0);
    p.add({2e-3 - 1e-5, 0, 0}, 1e-3, 1308.0);
    p.set_velocity(1, {0.0, 0.1, 0.0});
    dem::ContactParameters c;
    dem::SimulationSettings s;
    s.dt = c.collision_time / 50.0;
    s.gravity = {};
    s.skin = 1e-3;
    s.near_skin_share = share;
    dem::Simulation sim(std::move(p), c, s);
    sim.set_energy_tracking(true);
    sim.run(20);
    ASSERT_EQ(sim.contact_count(), 1u);
    ASSERT_EQ(sim.energy_ledger().spring_lost, 0.0);
    sim.particles().set_velocity(1, {20.0, 0.1, 0.0});
    const auto builds = sim.near_builds();
    sim.step();
    EXPECT_EQ(sim.contact_count(), 0u);
    EXPECT_EQ(sim.rebuilds(), 1u);  // the pair list is the constructor's: only the near lists changed
    if (share < 1.0) {
      EXPECT_GT(sim.near_builds(), builds);
    }
    lost.push_back(sim.energy_ledger().spring_lost);
  }
  EXPECT_GT(lost[0], 0.0);
  EXPECT_EQ(lost[0], lost[1]);
}

TEST(Simulation, FixedParticlesDoNotMove) {
  dem::Particles p;
  p.add_fixed({0, 0, 0}, 1e-3);
  p.add({0, 0, 1.99e-3}, 1e-3, 1308.0);
  dem::ContactParameters c;
  dem::SimulationSettings s;
  s.dt = c.collision_time / 50.0;
  dem::Simulation sim(std::move(p), c, s);
  sim.run(2000);
  EXPECT_EQ(sim.particles().z[0], 0.0);
  EXPECT_GT(sim.particles().z[1], 1.9e-3);
}

// A rotating wall's particles far from every free particle are left out of the pair search and
// placed only at rebuilds; the outermost of them (the sentinel) is placed at every step, and its
// displacement triggers the rebuilds. Here two wall particles, on circles of 5 and 3 cm about the
// axis, both far from everything at the start, turn a quarter turn into two resting spheres: both
// spheres must be struck. A third, on a circle of 6 cm beside them, never reaches anything and
// stays the sentinel. Without the sentinel nothing triggers a rebuild and the wall particles
// pass unseen; without the placement at rebuilds they never move.
TEST(Simulation, UnplacedWallParticlesStillStrikeWhatTheyReach) {
  dem::Particles p;
  p.add({0, 0, -0.05}, 1e-3, 1308.0);
  p.add({0, 0, -0.03}, 1e-3, 1308.0);
  p.add_fixed({0, 0.05, 0}, 1e-3, {}, -1);
  p.add_fixed({0, 0.03, 0}, 1e-3, {}, -1);
  p.add_fixed({0.02, 0.06, 0}, 1e-3, {}, -1);
  dem::ContactParameters c;
  c.collision_time = 1e-3;
  dem::SimulationSettings s;
  s.dt = c.collision_time / 20.0;
  s.gravity = {0, 0, 0};
  s.skin = 2e-4;
  dem::Simulation sim(std::move(p), c, s);
  const double omega = -std::acos(-1.0);  // a quarter turn, from +y to −z, in 0.5 s
  sim.set_fixed_rotation(omega);
  EXPECT_EQ(sim.active_fixed(), 0u);
  sim.run(static_cast<std::uint64_t>(0.6 / s.dt));
  for (std::size_t i : {0u, 1u})
    EXPECT_GT(norm(sim.particles().velocity(i)), 0.01) << "sphere " << i << " was never struck";
  EXPECT_GT(sim.rebuilds(), 100u);
}

TEST(Simulation, VelocityVerletIsSecondOrderOnAFreeFlight) {
  // Ballistic motion is integrated exactly by velocity Verlet (constant force).
  dem::Particles p;
  p.add({0, 0, 1.0}, 1e-3, 1308.0);
  p.set_velocity(0, {0.3, 0.0, 2.0});
  dem::ContactParameters c;
  dem::SimulationSettings s;
  s.dt = 1e-5;
  dem::Simulation sim(std::move(p), c, s);
  sim.run(10000);
  const double t = sim.time();
  EXPECT_NEAR(sim.particles().z[0], 1.0 + 2.0 * t - 0.5 * 9.81 * t * t, 1e-12);
  EXPECT_NEAR(sim.particles().x[0], 0.3 * t, 1e-12);
}

TEST(Simulation, StepTimersSplitThreadZerosTimeWithoutCountingAnyPartTwice) {
  // The timers are disjoint parts of thread 0's time in run(): their sum cannot exceed it, and
  // a thread alone waits for no one. (Counting a barrier's wait also in the rebuild or the
  // force time, as before, breaks the first; the check is an identity, not a speed.)
  for (int threads : {1, 2}) {
    dem::Particles p;
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b)
        for (int c = 0; c < 6; ++c) p.add({2.05e-3 * a, 2.05e-3 * b, 1.02e-3 + 2.05e-3 * c}, 1e-3, 1308.0);
    dem::ContactParameters cp;
    cp.collision_time = 1e-3;
    dem::SimulationSettings s;
    s.dt = cp.collision_time / 20.0;
    s.skin = 2e-5;  // rebuilds every few steps: the serial sections are timed too
    s.threads = threads;
    dem::Simulation sim(std::move(p), cp, s);
    sim.add_wall(dem::FlatWall{{0, 0, 0}, {0, 0, 1}, {}, 0.7});
    sim.set_timing(true);
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(3000);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const dem::StepTimers& t = sim.timers();
    EXPECT_GT(sim.rebuilds(), 100u);
    const double parts = t.forces + t.walls + t.rebuild + t.integrate + t.wait;
    EXPECT_LE(parts, elapsed) << threads << " thread(s)";
    EXPECT_GT(parts, 0.5 * elapsed) << threads << " thread(s): the parts leave most of the time out";
    EXPECT_GT(t.lanes[0] + t.lanes[1], 0.0);
    for (double v : {t.forces, t.walls, t.rebuild, t.integrate, t.wait}) EXPECT_GE(v, 0.0);
    if (threads == 1) {
      EXPECT_EQ(t.wait, 0.0);
      EXPECT_EQ(t.wait_threads, 0.0);
    } else {
      EXPECT_GT(t.wait, 0.0);
      EXPECT_GE(t.wait_threads, t.wait);
    }
  }
}
