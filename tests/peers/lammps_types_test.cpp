// The binning of a bed into LAMMPS types (dem/peers/lammps_types.hpp): checked by brute force over
// every pair of particles of a real loose bed, with LAMMPS's equation written out here again, so
// that the reported worst deviation is the true one and within the tolerance; the refusals; and
// the deck's text holds one pair_coeff per type pair and every particle once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "dem/engine/species.hpp"
#include "dem/peers/lammps_deck.hpp"
#include "dem/peers/lammps_types.hpp"
#include "dem/tumbler/filling.hpp"

namespace {

dem::Case ci_case() {
  dem::Case c;
  c.name = "types";
  c.radius = 0.02;
  c.contact.collision_time = 5e-4;
  c.dt_ratio = 20;
  return c;
}

// k_n of the pair (a, b) as the deck writes it.
double kn_of(const dem::LammpsTyping& t, int a, int b) {
  if (b != 0 && a > b) std::swap(a, b);
  for (const auto& p : t.pairs)
    if (p.a == a && p.b == b) return p.kn;
  ADD_FAILURE() << "no pair " << a << "-" << b;
  return NAN;
}

// m δ'' + η m δ' + k δ = 0, solved here without the library's helpers.
struct Deviation {
  double tc = 0, e = 0;
};
Deviation deviation(double kn, double eta, double m, const dem::Case& c) {
  const double tc = std::numbers::pi / std::sqrt(kn / m - eta * eta / 4);
  const double e = std::exp(-eta / 2 * tc);
  return {std::fabs(tc / c.contact.collision_time - 1), std::fabs(e / c.contact.restitution - 1)};
}

TEST(LammpsTypes, EveryPairOfTheBedIsWithinTheToleranceAndTheWorstIsReported) {
  const dem::Case c = ci_case();
  const dem::Particles bed = dem::fill_loose_bed(c, 3);
  for (const double tol : {0.02, 0.01, 0.004}) {
    const dem::LammpsTyping t = dem::type_bed(bed, 0, c, tol);
    const double eta = t.pairs.front().damping;
    Deviation worst;
    for (std::size_t i = 0; i < bed.size(); ++i) {
      ASSERT_GE(t.type_of[i], 1);
      const int species = t.types[static_cast<std::size_t>(t.type_of[i] - 1)].species;
      ASSERT_EQ(species, bed.species[i]) << "a type holds one species only";
      const Deviation w = deviation(kn_of(t, t.type_of[i], 0), eta, bed.mass[i], c);  // the smooth wall
      worst.tc = std::max(worst.tc, w.tc), worst.e = std::max(worst.e, w.e);
      for (std::size_t j = i; j < bed.size(); ++j) {
        const double m = bed.mass[i] * bed.mass[j] / (bed.mass[i] + bed.mass[j]);
        const Deviation d = deviation(kn_of(t, t.type_of[i], t.type_of[j]), eta, m, c);
        worst.tc = std::max(worst.tc, d.tc), worst.e = std::max(worst.e, d.e);
      }
    }
    EXPECT_LE(worst.tc, tol) << t.bins << " bins";
    EXPECT_LE(worst.e, tol);
    // The report bounds the bed's pairs, and is tight (the bins' extremes are particles of the bed).
    const double reported = t.pairs[t.worst_tc].tc_deviation;
    EXPECT_GE(reported, worst.tc * (1 - 1e-9));
    EXPECT_LE(reported, worst.tc * 1.02 + 1e-12);
    if (tol == 0.01) EXPECT_EQ(t.bins, 8) << "±5 %: mass spread 1.35, ~0.075/N in tc";
  }
}

TEST(LammpsTypes, MoreBinsForATighterToleranceAndOneForAMonodisperseSpecies) {
  dem::Case c = ci_case();
  const dem::Particles bed = dem::fill_loose_bed(c, 3);
  EXPECT_LT(dem::type_bed(bed, 0, c, 0.02).bins, dem::type_bed(bed, 0, c, 0.005).bins);
  c.small.polydispersity = c.large.polydispersity = 0;
  const dem::Particles mono = dem::fill_loose_bed(c, 3);
  const dem::LammpsTyping t = dem::type_bed(mono, 0, c, 0.001);
  EXPECT_EQ(t.bins, 1);
  EXPECT_EQ(t.types.size(), 2u);
  EXPECT_LT(t.pairs[t.worst_tc].tc_deviation, 1e-12);
}

TEST(LammpsTypes, RoughWallParticlesTakeOneMoreTypeAndTheWallsFriction) {
  dem::Case c = ci_case();
  c.wall = dem::WallKind::rough;
  c.mu_wall = 0.4;
  const dem::Particles bed = dem::fill_loose_bed(c, 3);
  const dem::LammpsTyping t = dem::type_bed(bed, 100, c, 0.01);
  ASSERT_EQ(t.wall_type, static_cast<int>(t.types.size()));
  EXPECT_EQ(t.types.back().species, dem::kWall);
  EXPECT_EQ(t.types.back().count, 100u);
  for (const auto& p : t.pairs) EXPECT_EQ(p.mu, p.b == t.wall_type ? 0.4 : c.mu);
}

TEST(LammpsTypes, RefusesWhatLammpsOrTheWayBackCannotCarry) {
  dem::Case c = ci_case();
  const dem::Particles bed = dem::fill_loose_bed(c, 3);
  const auto message = [&](const dem::Case& k, double tol) {
    try {
      dem::type_bed(bed, 0, k, tol);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no refusal");
  };
  EXPECT_NE(message(c, 0).find("--tolerance = 0: must be in [0.001, 0.2]"), std::string::npos) << message(c, 0);
  EXPECT_NE(message(c, 0.5).find("--tolerance = 0.5: must be in [0.001, 0.2]"), std::string::npos);
  dem::Case literal = c;
  literal.contact.tangential = dem::TangentialModel::literal_sign;
  EXPECT_NE(message(literal, 0.01).find("contact.tangential = \"literal-sign\""), std::string::npos) << message(literal, 0.01);
  dem::Case overlap = c;
  overlap.small.polydispersity = 0.4;
  overlap.large.polydispersity = 0.4;  // 2.8 mm reaches 2.4 mm
  EXPECT_NE(message(overlap, 0.01).find("the species' sizes overlap"), std::string::npos) << message(overlap, 0.01);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(LammpsDeck, OnePairCoeffPerTypePairOneWallFixPerTypeEveryParticleOnce) {
  const dem::Case c = ci_case();
  const dem::Particles bed = dem::fill_loose_bed(c, 3);
  const dem::LammpsTyping t = dem::type_bed(bed, 0, c, 0.01);
  dem::LammpsDeckInput in;
  in.c = &c;
  in.case_path = "types.toml";
  in.bed_source = "a loose bed";
  in.bed = &bed;
  in.typing = &t;
  const dem::LammpsDeck d = dem::make_lammps_deck(in);
  const std::size_t n = t.types.size();
  EXPECT_EQ(count(d.contacts, "\npair_coeff "), n * (n + 1) / 2);
  EXPECT_EQ(count(d.walls, "wall/gran/region granular hooke"), n);
  EXPECT_EQ(d.data.rfind(dem::kLammpsDataHeader, 0), 0u);
  EXPECT_NE(d.data.find(std::to_string(bed.size()) + " atoms\n" + std::to_string(n) + " atom types"), std::string::npos);
  EXPECT_EQ(count(d.data, "\n"), bed.size() * 2 + 14);  // Atoms and Velocities, and 14 lines of header and headings
  // 5 ms frames for the tracker, 10 ms series: every 200 steps of 25 µs.
  EXPECT_EQ(d.stride, 200u);
  EXPECT_NE(d.input.find("dump_modify frames sort id format float %.10g time yes"), std::string::npos);
  EXPECT_NE(d.input.find("id type diameter mass x y z vx vy vz omegax omegay omegaz"), std::string::npos);
}

}  // namespace
