// to_toml ∘ parse_case is the identity on valid cases: a RapidCheck property over random valid
// cases with full-precision values (not just round numbers), and the shipped example.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cstdint>

#include "case_text.hpp"
#include "dem/tumbler/case.hpp"

namespace {

// A double in [lo, hi] with ~52 random bits, so the round trip is tested at full precision.
rc::Gen<double> real(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange<std::int64_t>(0, std::int64_t{1} << 52),
                      [lo, hi](std::int64_t k) {
                        return lo + (hi - lo) * (static_cast<double>(k) / 4503599627370496.0);
                      });
}
// Diameters as parse_case makes them: a d_mm double divided by 1000.
rc::Gen<double> diameter_from_mm(double lo_mm, double hi_mm) {
  return rc::gen::map(real(lo_mm, hi_mm), [](double mm) { return mm / 1000.0; });
}

rc::Gen<dem::Case> valid_case() {
  return rc::gen::exec([] {
    dem::Case c;
    c.name = *rc::gen::element<std::string>("a", "scaled-smooth", "run_7.b", "X-1");
    c.radius = *real(0.02, 1.0);
    c.fill = *real(1e-3, 0.95);
    c.rpm = *real(0.1, 60.0);
    c.wall = *rc::gen::element(dem::WallKind::smooth, dem::WallKind::rough);
    if (c.wall == dem::WallKind::rough) c.wall_particle_diameter = *diameter_from_mm(0.1, 10.0);
    c.mu_wall = *real(0.0, 10.0);
    c.density = *real(100.0, 20000.0);
    c.mu = *real(0.0, 10.0);
    c.packing_fraction = *real(0.3, 0.74);
    c.small.diameter = *diameter_from_mm(0.1, 1.9);
    c.large.diameter = *diameter_from_mm(2.0, 3.5);  // ≤ R/4 with p < 0.14 for R ≥ 2 cm
    c.small.polydispersity = *real(0.0, 0.49);
    c.large.polydispersity = *real(0.0, 0.14);
    c.small.volume_share = *real(0.01, 0.99);
    c.large.volume_share = 1.0 - c.small.volume_share;
    c.contact.collision_time = *real(1e-6, 1e-2);
    c.contact.restitution = *real(1e-3, 1.0);
    c.contact.stiffness_ratio = *real(1e-3, 1.0);
    c.contact.tangential = *rc::gen::element(dem::TangentialModel::cundall_strack,
                                             dem::TangentialModel::literal_sign);
    c.contact.clamp_attraction = *rc::gen::arbitrary<bool>();
    c.dt_ratio = *real(5.0, 1e4);
    c.skin = *diameter_from_mm(0.0, 10.0);
    c.resort_every = static_cast<std::uint64_t>(*rc::gen::inRange<std::int64_t>(0, 1000000001));
    c.settle_time = *real(0.0, 1e4);
    c.duration = *real(1e-3, 1e6);
    c.seed = static_cast<std::uint64_t>(*rc::gen::inRange<std::int64_t>(0, INT64_MAX));
    c.threads = *rc::gen::inRange(1, 257);
    c.series_interval = *real(2e-3, 1e6);  // ≥ the largest possible Δt = 1e-2 / 5
    c.profile_interval = *real(2e-3, 1e6);
    c.snapshot_interval = *real(2e-3, 1e6);
    c.checkpoint_wall_seconds = *real(1.0, 1e6);
    c.pictures = *rc::gen::arbitrary<bool>();
    c.energy_budget = *rc::gen::arbitrary<bool>();
    c.upstream_trajectories = *rc::gen::arbitrary<bool>();
    return c;
  });
}

RC_GTEST_PROP(CaseRoundTrip, ParseOfToTomlReproducesTheCase, ()) {
  const dem::Case c = *valid_case();
  const std::string text = dem::to_toml(c);
  const dem::Case back = dem::parse_case(text, "to_toml");
  RC_ASSERT(dem::same_case(back, c));
  RC_ASSERT(dem::to_toml(back) == text);
}

TEST(CaseRoundTrip, ExampleCaseSurvivesAndDefaultsBecomeExplicit) {
  const dem::Case c = dem::parse_case(io_test::kValidCase);
  const std::string text = dem::to_toml(c);
  EXPECT_TRUE(dem::same_case(dem::parse_case(text), c));
  EXPECT_NE(text.find("stiffness_ratio = 0.2857142857142857"), std::string::npos) << text;
  EXPECT_NE(text.find("d_mm = 2.0"), std::string::npos) << text;
  EXPECT_EQ(text.find("wall_particle_d_mm"), std::string::npos) << "smooth wall wrote d_w";
}

TEST(CaseRoundTrip, SameCaseSeesEveryChange) {
  const dem::Case c = dem::parse_case(io_test::kValidCase);
  dem::Case d = c;
  d.large.polydispersity = std::nextafter(d.large.polydispersity, 1.0);
  EXPECT_FALSE(dem::same_case(c, d));
  d = c;
  d.contact.clamp_attraction = true;
  EXPECT_FALSE(dem::same_case(c, d));
  d = c;
  d.seed += 1;
  EXPECT_FALSE(dem::same_case(c, d));
  d = c;
  d.resort_every = 0;  // changes the order of force sums, so the trajectory: no resume across it
  EXPECT_FALSE(dem::same_case(c, d));
}

}  // namespace
