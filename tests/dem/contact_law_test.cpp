// Properties of the contact law that must hold for every pair and state.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "dem/engine/contact/law.hpp"
#include "dem/engine/simulation.hpp"
#include "generators.hpp"

using dem::Vec3;

namespace {

dem::Simulation pair_sim(dem::Particles p, double mu = 0.7) {
  dem::ContactParameters c;
  dem::SimulationSettings s;
  s.dt = c.collision_time / 50.0;
  s.gravity = {};
  s.friction = mu;
  return dem::Simulation(std::move(p), c, s);
}

// Rotation about a random axis (Rodrigues).
struct Rotation {
  Vec3 k;
  double a;
  Vec3 operator()(const Vec3& v) const {
    return v * std::cos(a) + cross(k, v) * std::sin(a) + k * dot(k, v) * (1 - std::cos(a));
  }
};

double rel(const Vec3& a, const Vec3& b) { return norm(a - b) / std::max(norm(b), 1e-30); }

}  // namespace

RC_GTEST_PROP(ContactLaw, ForcesAreEqualAndOpposite, ()) {
  auto sim = pair_sim(testgen::touching_pair());
  const auto& p = sim.particles();
  RC_ASSERT(norm(p.force(0) + p.force(1)) <= 1e-12 * norm(p.force(0)));
}

RC_GTEST_PROP(ContactLaw, ConservesAngularMomentum, ()) {
  auto sim = pair_sim(testgen::touching_pair());
  const auto& p = sim.particles();
  const Vec3 l = p.torque(0) + p.torque(1) + cross(p.position(0), p.force(0)) +
                 cross(p.position(1), p.force(1));
  const double scale = norm(p.force(0)) * 0.01 + norm(p.torque(0)) + norm(p.torque(1));
  RC_ASSERT(norm(l) <= 1e-12 * scale);
}

RC_GTEST_PROP(ContactLaw, SwappingTheParticlesFlipsTheForce, ()) {
  const auto a = testgen::touching_pair();
  dem::Particles b;  // the same two particles in the other order
  for (int i : {1, 0}) {
    const auto k = b.add(a.position(i), a.radius[i], a.mass[i] / (4.0 / 3.0 * M_PI * std::pow(a.radius[i], 3)));
    b.set_velocity(k, a.velocity(i));
    b.set_spin(k, a.spin(i));
  }
  auto sa = pair_sim(a), sb = pair_sim(b);
  RC_ASSERT(rel(sb.particles().force(1), sa.particles().force(0)) <= 1e-12);
  RC_ASSERT(rel(sb.particles().torque(1), sa.particles().torque(0)) <= 1e-12);
}

RC_GTEST_PROP(ContactLaw, TranslatesAndRotatesWithThePair, ()) {
  const auto a = testgen::touching_pair();
  const Rotation rot{testgen::unit(), testgen::uniform(0.0, 2 * M_PI)};
  const Vec3 shift = testgen::vec(0.05);
  dem::Particles b = a;
  for (std::size_t i = 0; i < 2; ++i) {
    b.set_position(i, rot(a.position(i)) + shift);
    b.set_velocity(i, rot(a.velocity(i)));
    b.set_spin(i, rot(a.spin(i)));
  }
  auto sa = pair_sim(a), sb = pair_sim(b);
  for (std::size_t i = 0; i < 2; ++i) {
    RC_ASSERT(rel(sb.particles().force(i), rot(sa.particles().force(i))) <= 1e-9);
    RC_ASSERT(rel(sb.particles().torque(i), rot(sa.particles().torque(i))) <= 1e-9);
  }
}

RC_GTEST_PROP(ContactLaw, ZeroForceWithoutOverlap, ()) {
  auto p = testgen::touching_pair();
  // Move particle 1 out along the line of centres until there is a gap.
  const Vec3 d = p.position(1) - p.position(0);
  const double gap = testgen::uniform(1e-9, 1e-3);
  p.set_position(1, p.position(0) + d / norm(d) * (p.radius[0] + p.radius[1] + gap));
  auto sim = pair_sim(p);
  RC_ASSERT(norm(sim.particles().force(0)) == 0.0);
  RC_ASSERT(norm(sim.particles().torque(1)) == 0.0);
}

// Every step of random collisions: |F_t| ≤ μ F_n⁺ and the history lies in the tangent plane.
struct Watch : dem::ContactObserver {
  double mu = 0.0, worst_excess = 0.0, worst_off_plane = 0.0;
  void on_contact(const dem::ContactSample& s) override {
    const double ft = norm(s.tangential_force);
    worst_excess = std::max(worst_excess, ft - mu * std::max(s.normal_force, 0.0) * (1 + 1e-12));
    if (ft > 0) worst_off_plane = std::max(worst_off_plane, std::fabs(dot(s.tangential_force, s.normal)) / ft);
  }
};

RC_GTEST_PROP(ContactLaw, CoulombLimitAndTangentPlaneHoldEveryStep, ()) {
  auto p = testgen::touching_pair();
  // Approach along the line of centres with a random oblique velocity and spin.
  p.set_velocity(0, testgen::vec(1.0));
  const double mu = testgen::uniform(0.0, 1.5);
  auto sim = pair_sim(p, mu);
  Watch w;
  w.mu = mu;
  sim.set_observer(&w);
  sim.run(200);
  RC_ASSERT(w.worst_excess <= 0.0);
  RC_ASSERT(w.worst_off_plane <= 1e-12);
}

TEST(ContactLaw, DerivedConstantsFollowThePaper) {
  dem::ContactParameters c;  // Δt_c = 1e-4 s, e = 0.87
  const dem::ContactLaw law(c);
  EXPECT_NEAR(law.gamma(), -std::log(0.87) / 1e-4, 1e-9);
  EXPECT_GT(law.gamma(), 0.0);  // the paper prints ln e / Δt, whose sign would be negative
  const double m = 4.3e-5;
  EXPECT_NEAR(law.normal_stiffness(m), m * (std::pow(M_PI / 1e-4, 2) + std::pow(law.gamma(), 2)),
              1e-9 * law.normal_stiffness(m));
  EXPECT_DOUBLE_EQ(law.tangential_stiffness(m), 2.0 / 7.0 * law.normal_stiffness(m));
}

TEST(ContactLaw, RejectsParametersOutOfRange) {
  dem::ContactParameters c;
  c.restitution = 1.2;
  EXPECT_THROW(dem::ContactLaw{c}, std::invalid_argument);
  c.restitution = 0.87;
  c.collision_time = -1.0;
  EXPECT_THROW(dem::ContactLaw{c}, std::invalid_argument);
  dem::Faults f;
  EXPECT_THROW(dem::inject_fault(f, "no-such-fault"), std::invalid_argument);
}

TEST(Simulation, RefusesATimeStepBeyondTheStableBound) {
  dem::ContactParameters c;
  const double bound = dem::ContactLaw(c).stable_time_step();
  dem::SimulationSettings s;
  s.dt = 1.01 * bound;
  dem::Particles p;
  p.add({0, 0, 0}, 1e-3, 1308.0);
  try {
    dem::Simulation sim(p, c, s);
    FAIL() << "an unstable dt was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stable bound"), std::string::npos) << e.what();
  }
  s.dt = 0.99 * bound;
  EXPECT_NO_THROW(dem::Simulation(p, c, s));
}
