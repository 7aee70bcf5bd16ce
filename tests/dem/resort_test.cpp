// The periodic spatial re-sort (Simulation::reorder, resort): a reorder changes no particle's
// state, histories and the rebuild schedule follow their particles, a resume between re-sorts is
// exact, and checkpoints from before the re-sort still load and continue bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include "dem/engine/binary_io.hpp"
#include "legacy_scene.hpp"

namespace {

using Arrays = std::vector<const std::vector<double>*>;
Arrays state_of(const dem::Particles& p) {
  return {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz,
          &p.radius, &p.inv_mass};
}

void expect_bit_identical(const dem::Particles& a, const dem::Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  const Arrays sa = state_of(a), sb = state_of(b);
  for (std::size_t k = 0; k < sa.size(); ++k)
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ((*sa[k])[i], (*sb[k])[i]) << "array " << k << " particle " << i;
  EXPECT_EQ(a.species, b.species);
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

// A random permutation of all slots, fixed particles included (resort() keeps those in place;
// reorder() must not depend on it).
std::vector<std::size_t> shuffled(std::size_t n, unsigned seed) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937_64(seed));
  return order;
}

}  // namespace

TEST(Resort, ReorderChangesNoParticleAndTheRunContinuesAlike) {
  auto a = legacy::scene(), b = legacy::scene();
  a.run(75000);  // the spheres have fallen into a heap: many contacts, with histories
  b.run(75000);
  ASSERT_GT(a.contact_count(), 15u);
  b.reorder(shuffled(b.particles().size(), 7));
  ASSERT_NE(b.ids()[0], 0u);
  expect_bit_identical(a.particles(), b.particles_by_id());
  // Forces from the remapped pair list and histories, at this instant: only the order of the
  // sums differs.
  a.compute_forces();
  b.compute_forces();
  const dem::Particles pb = b.particles_by_id();
  double fscale = 0.0;
  for (double f : a.particles().fx) fscale = std::max(fscale, std::fabs(f));
  ASSERT_GT(fscale, 0.0);
  for (const auto& [fa, fb] : {std::pair{&a.particles().fx, &pb.fx}, {&a.particles().fy, &pb.fy},
                               {&a.particles().fz, &pb.fz}, {&a.particles().tx, &pb.tx}})
    EXPECT_LE(max_abs_diff(*fa, *fb), 1e-12 * fscale);
  // The same rebuilds (displacements since the last rebuild followed their particles) and the
  // same motion to round-off.
  const auto r0 = a.rebuilds(), rb0 = b.rebuilds();
  for (int k = 0; k < 500; ++k) {  // step by step: a lost x0_ shows as a rebuild at once
    a.step();
    b.step();
    ASSERT_EQ(a.rebuilds() - r0, b.rebuilds() - rb0) << k;
  }
  const dem::Particles qb = b.particles_by_id();
  EXPECT_LE(max_abs_diff(a.particles().z, qb.z), 1e-12);
  EXPECT_LE(max_abs_diff(a.particles().wx, qb.wx), 1e-6);
  EXPECT_NEAR(a.elastic_energy(), b.elastic_energy(), 1e-9 * a.elastic_energy());
}

TEST(Resort, ResortKeepsFixedSlotsAndSortsFreeParticlesInSpace) {
  auto sim = legacy::scene();
  sim.run(20000);
  sim.reorder(shuffled(sim.particles().size(), 3));  // now fixed particles are anywhere
  std::vector<bool> fixed_before;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) fixed_before.push_back(sim.particles().fixed(i));
  const dem::Particles before = sim.particles_by_id();
  sim.resort();
  EXPECT_EQ(sim.resorts(), 1u);
  for (std::size_t i = 0; i < sim.particles().size(); ++i) EXPECT_EQ(sim.particles().fixed(i), fixed_before[i]) << i;
  expect_bit_identical(before, sim.particles_by_id());
  // Free particles in non-decreasing x cell (cells 2 r_max wide).
  const auto& p = sim.particles();
  double rmax = 0, xmin = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.fixed(i)) rmax = std::max(rmax, p.radius[i]), xmin = std::min(xmin, p.x[i]);
  double last = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed(i)) continue;
    const double cell = std::floor((p.x[i] - xmin) / (2 * rmax));
    EXPECT_GE(cell, last) << i;
    last = cell;
  }
}

TEST(Resort, ResumeBetweenResortsEqualsTheUninterruptedRun) {
  auto a = legacy::scene();
  a.set_resort_every(7000);
  a.run(74000);  // 4000 steps after a re-sort, the next at 77000
  std::stringstream ckpt;
  a.save(ckpt);
  a.run(11000);
  EXPECT_EQ(a.resorts(), 12u);
  ASSERT_GT(a.contact_count(), 15u);
  dem::Simulation b(dem::Particles{}, dem::ContactParameters{}, dem::SimulationSettings{});
  b.load(ckpt);
  EXPECT_EQ(b.settings().resort_every, 7000u);
  b.run(11000);
  EXPECT_EQ(a.ids(), b.ids());
  EXPECT_EQ(a.resorts(), b.resorts());
  expect_bit_identical(a.particles(), b.particles());
}

TEST(Resort, CheckpointFromBeforeTheResortLoadsAndContinuesExactly) {
  // Saved by the code of commit 0483c58 (tests/dem/make_legacy_checkpoint.cpp): no order
  // section. It loads with ids in slot order and re-sorting off, and 3000 steps later is where
  // that code was.
  std::ifstream f(TUMBLER_TEST_DATA "/checkpoint_v1.bin", std::ios::binary);
  ASSERT_TRUE(f);
  dem::Simulation sim(dem::Particles{}, dem::ContactParameters{}, dem::SimulationSettings{});
  sim.load(f);
  ASSERT_EQ(sim.ids().size(), sim.particles().size());
  for (std::size_t k = 0; k < sim.ids().size(); ++k) EXPECT_EQ(sim.ids()[k], k);
  EXPECT_EQ(sim.settings().resort_every, 0u);
  // A new-format save of it loads back to the same state.
  std::stringstream again;
  sim.save(again);
  dem::Simulation copy(dem::Particles{}, dem::ContactParameters{}, dem::SimulationSettings{});
  copy.load(again);
  sim.run(3000);
  copy.run(3000);
  std::ifstream r(TUMBLER_TEST_DATA "/checkpoint_v1_after.bin", std::ios::binary);
  ASSERT_TRUE(r);
  const auto& p = sim.particles();
  for (const auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) {
    std::vector<double> want;
    dem::binary::get_vec(r, want);
    ASSERT_EQ(want.size(), a->size());
    for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ((*a)[i], want[i]) << i;
  }
  expect_bit_identical(sim.particles(), copy.particles());
}
