// The LAMMPS dump reader (dem/peers/lammps_dump.hpp) on hand-written dumps with exact values, its
// error messages on bad input, and that a configuration's observables come out the same whether
// computed from the Particles directly or from its dump (dem/analysis/observables.hpp): the
// guarantee `tumbler compare-lammps` rests on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dem/tumbler/filling.hpp"
#include "dem/peers/lammps_dump.hpp"
#include "dem/analysis/observables.hpp"

namespace {

// Two frames; columns in LAMMPS's order but shuffled, an extra column (fx) to ignore, the
// second frame without spins and without ITEM: TIME.
const char* kDump = R"(ITEM: TIMESTEP
51880
ITEM: TIME
0.10376
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS ff ff ff
-0.036 0.036
-0.036 0.036
-0.036 0.036
ITEM: ATOMS id type x y z vx vy vz diameter mass fx omegax omegay omegaz
7 2 0.01 0.02 -0.03 0 0 0.5 0.004 4.38e-05 9 0 0 0
2 1 -0.001 0.002 -0.003 -0.1 0 0 0.002 5.5e-06 9 0 0 -4
5 1 1e-3 2e-3 3e-3 0.1 0.2 0.3 0.0021 6e-06 9 1 2 3

ITEM: TIMESTEP
56880
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff ff ff
-0.036 0.036
-0.036 0.036
-0.036 0.036
ITEM: ATOMS id type diameter mass x y z vx vy vz
1 1 0.002 5.5e-06 0.001 0.002 0.003 0.25 -0.5 1
3 2 0.004 4.4e-05 -0.001 -0.002 -0.003 0 0 0
)";

TEST(LammpsDump, ReadsFramesExactlyInIdOrder) {
  std::istringstream in(kDump);
  const auto frames = dem::read_lammps_dump(in, "test.dump");
  ASSERT_EQ(frames.size(), 2u);
  const auto& f = frames[0];
  EXPECT_EQ(f.step, 51880);
  EXPECT_TRUE(f.has_time);
  EXPECT_EQ(f.time, 0.10376);
  EXPECT_TRUE(f.spins);
  EXPECT_EQ(f.line, 1);
  EXPECT_EQ(f.small, 2u);
  EXPECT_EQ(f.large, 1u);
  const auto& p = f.particles;
  ASSERT_EQ(p.size(), 3u);
  // id order 2, 5, 7
  EXPECT_EQ(p.species[0], dem::kSmall);
  EXPECT_EQ(p.species[1], dem::kSmall);
  EXPECT_EQ(p.species[2], dem::kLarge);
  EXPECT_EQ(p.radius[0], 0.001);
  EXPECT_EQ(p.radius[1], 0.00105);
  EXPECT_EQ(p.radius[2], 0.002);
  EXPECT_EQ(p.mass[0], 5.5e-06);  // the file's mass, exactly
  EXPECT_EQ(p.mass[1], 6e-06);
  EXPECT_EQ(p.mass[2], 4.38e-05);
  EXPECT_EQ(p.inv_mass[2], 1.0 / 4.38e-05);
  EXPECT_EQ(p.x[0], -0.001);
  EXPECT_EQ(p.y[0], 0.002);
  EXPECT_EQ(p.z[0], -0.003);
  EXPECT_EQ(p.x[1], 1e-3);
  EXPECT_EQ(p.z[2], -0.03);
  EXPECT_EQ(p.vx[0], -0.1);
  EXPECT_EQ(p.vx[1], 0.1);
  EXPECT_EQ(p.vy[1], 0.2);
  EXPECT_EQ(p.vz[1], 0.3);
  EXPECT_EQ(p.vz[2], 0.5);
  EXPECT_EQ(p.wz[0], -4.0);
  EXPECT_EQ(p.wx[1], 1.0);
  EXPECT_EQ(p.wy[1], 2.0);
  EXPECT_EQ(p.wz[1], 3.0);
  const auto& g = frames[1];
  EXPECT_EQ(g.step, 56880);
  EXPECT_FALSE(g.has_time);
  EXPECT_FALSE(g.spins);
  EXPECT_EQ(g.line, 16);
  ASSERT_EQ(g.particles.size(), 2u);
  EXPECT_EQ(g.particles.vx[0], 0.25);
  EXPECT_EQ(g.particles.vy[0], -0.5);
  EXPECT_EQ(g.particles.vz[0], 1.0);
  EXPECT_EQ(g.particles.wz[0], 0.0);
  EXPECT_EQ(g.particles.species[1], dem::kLarge);
  // Kinetic energy of frame 2 by hand: 1/2 · 5.5e-6 · (0.0625 + 0.25 + 1).
  const auto o = dem::observe_tumbler(g.particles, {});
  EXPECT_DOUBLE_EQ(o.ke_translational, 0.5 * 5.5e-6 * 1.3125);
  EXPECT_EQ(o.ke_rotational, 0.0);
}

// The message of the error thrown on reading `text`.
std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    dem::read_lammps_dump(in, "bad.dump");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("test text lacks '" + from + "'");
  return s.replace(at, from.size(), to);
}

TEST(LammpsDump, ErrorsNameFileLineAndWhatWasExpected) {
  const std::string s = kDump;
  // A missing required column: the header line (11) and the column named, the columns found.
  std::string e = error_of(replaced(s, " mass fx", " fx"));
  EXPECT_NE(e.find("bad.dump:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("lacks column 'mass'"), std::string::npos) << e;
  EXPECT_NE(e.find("found: id type x y z vx vy vz diameter fx omegax omegay omegaz"), std::string::npos) << e;
  // Scaled coordinates are not read.
  e = error_of(replaced(s, "id type x y z", "id type xs y z"));
  EXPECT_NE(e.find("bad.dump:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("lacks column 'x'"), std::string::npos) << e;
  // Two of three spin columns.
  e = error_of(replaced(s, " omegax omegay omegaz", " omegax omegay"));
  EXPECT_NE(e.find("bad.dump:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("2 of the columns omegax omegay omegaz"), std::string::npos) << e;
  // Not a dump.
  e = error_of("LAMMPS data file\n\n3 atoms\n");
  EXPECT_NE(e.find("bad.dump:1: expected 'ITEM: TIMESTEP', found 'LAMMPS data file'"), std::string::npos) << e;
  // One edit of the text, the message it must give.
  struct Case {
    const char *from, *to, *message;
  };
  const Case cases[] = {
      // A frame that ends early (the first frame claims 4 atoms: its fourth row is the blank line 15).
      {"ATOMS\n3\n", "ATOMS\n4\n", "bad.dump:15: atom row 4: expected 14 numbers"},
      {"3 2 0.004 4.4e-05 -0.001 -0.002 -0.003 0 0 0\n", "", "ends after 1 of 2 atom rows"},
      // Bad values on a row: its line.
      {"7 2 0.01", "7 3 0.01", "bad.dump:12: atom type 3: expected 1 (small) or 2 (large)"},
      {"5 1 1e-3", "2 1 1e-3", "bad.dump:14: atom id 2 appears twice"},
      {"0.0021 6e-06", "0.0021 -6e-06", "bad.dump:14: mass"},
      {"0.1 0.2 0.3", "0.1 abc 0.3", "bad.dump:14: atom row 3: expected 14 numbers"},
      {"-0.1 0 0 0.002", "-0.1 0 0 0.002 7", "bad.dump:13: atom row 2: more than the header's 14 columns"},
      {"51880", "5188x", "bad.dump:2: expected the step number (an integer), found '5188x'"},
  };
  for (const Case& c : cases) {
    e = error_of(replaced(s, c.from, c.to));
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
  }
}

// A known configuration: a bed below the plane z = z0 + y tan 30° inside the sphere R, on a
// jittered lattice, ±5 % sizes, in solid-body rotation about x plus a downhill shear layer on top.
dem::Particles known_bed() {
  const double R = 0.035, d = 0.0026, beta = 30.0 * std::numbers::pi / 180.0, z0 = -0.008, omega = 1.5708;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  dem::Particles p;
  const double down_y = -std::cos(beta), down_z = -std::sin(beta);  // downhill: towards −y
  for (double x = -R; x < R; x += d)
    for (double y = -R; y < R; y += d)
      for (double z = -R; z < R; z += d) {
        const dem::Vec3 q{x + 0.1 * d * u(rng), y + 0.1 * d * u(rng), z + 0.1 * d * u(rng)};
        const double depth = (z0 + q.y * std::tan(beta) - q.z) * std::cos(beta);
        if (depth < 0 || norm(q) > R - 0.003) continue;
        const bool large = u(rng) > 0.8;
        const double r = (large ? 0.002 : 0.001) * (1 + 0.05 * u(rng));
        const auto i = p.add(q, r, 1308.0, large ? dem::kLarge : dem::kSmall);
        dem::Vec3 v{0, -omega * q.z, omega * q.y};
        if (depth < 0.006) {
          const double s = 0.3 * (1 - depth / 0.006) + 0.05 * u(rng);
          v.y += s * down_y;
          v.z += s * down_z;
        }
        p.set_velocity(i, v);
        p.set_spin(i, {u(rng) * 20, u(rng) * 20, u(rng) * 20});
      }
  return p;
}

TEST(LammpsDump, ObservablesFromTheDumpEqualThoseFromTheParticles) {
  const dem::Particles p = known_bed();
  ASSERT_GT(p.size(), 1000u);
  std::stringstream dump;
  dem::write_lammps_dump_frame(dump, 1000, 0.002, p, 0.036);
  const auto frames = dem::read_lammps_dump(dump, "known.dump");
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].particles.size(), p.size());
  const dem::ObservableSettings set{0.035, 4e-3};
  const auto a = dem::observe_tumbler(p, set);
  const auto b = dem::observe_tumbler(frames[0].particles, set);
  // The configuration is one the analysis can read (the test would be empty otherwise).
  EXPECT_NEAR(a.angle_deg, 30.0, 2.0);
  EXPECT_TRUE(std::isfinite(a.flowing_layer));
  EXPECT_GT(a.surface_velocity, 0.05);
  EXPECT_GT(a.ke_rotational, 0.0);
  // Every observable to the last bit: the dump carries all digits, in the same order.
  for (const auto& info : dem::observable_list()) {
    SCOPED_TRACE(info.key);
    EXPECT_TRUE(std::isfinite(a.*info.member));
    EXPECT_EQ(a.*info.member, b.*info.member);
  }
}

}  // namespace
