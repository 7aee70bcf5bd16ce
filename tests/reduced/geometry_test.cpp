// Bed geometry against closed forms: volume, hemisphere area, inert core, pass period, I_max.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <numbers>

#include "reduced/geometry.hpp"
#include "reduced/gsl_util.hpp"

using namespace reduced;
using std::numbers::pi;

TEST(Geometry, HemisphereAreaAndExtent) {
  const Bed bed = make_bed(0.07, 0.5);
  EXPECT_NEAR(bed.surface_height, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(bed.x_end, 0.07);
  for (double x : {0.0, 0.01, 0.05, 0.069})
    EXPECT_NEAR(bed_area(bed, x), pi * (0.07 * 0.07 - x * x) / 2, 1e-15);
}

RC_GTEST_PROP(Geometry, VolumeOfSlicesIsTheFill, ()) {
  const double fill = *rc::gen::map(rc::gen::inRange(1, 999), [](int k) { return k / 1000.0; });
  const Bed bed = make_bed(0.05, fill);
  const double v =
      2.0 * gsl::integrate([&](double x) { return bed_area(bed, x); }, 0.0, bed.x_bed);
  RC_ASSERT(std::fabs(v / (4.0 * pi * std::pow(0.05, 3) / 3.0) - fill) < 1e-9);
}

RC_GTEST_PROP(Geometry, ActivePlusInertIsTheBed, ()) {
  const double fill = *rc::gen::map(rc::gen::inRange(1, 999), [](int k) { return k / 1000.0; });
  const double xi = *rc::gen::map(rc::gen::inRange(0, 1000), [](int k) { return k / 1000.0; });
  const Bed bed = make_bed(0.07, fill);
  const double x = xi * bed.radius;
  RC_ASSERT(std::fabs(active_area(bed, x) + inert_area(bed, x) - bed_area(bed, x)) < 1e-15);
  if (fill <= 0.5) RC_ASSERT(inert_area(bed, x) == 0.0);
  if (x >= bed.x_end) RC_ASSERT(active_area(bed, x) < 1e-12);
}

TEST(Geometry, InertCoreAboveHalfFill) {
  const Bed bed = make_bed(0.07, 0.7);
  const double h = bed.surface_height;
  ASSERT_GT(h, 0.0);
  EXPECT_NEAR(inert_area(bed, 0.0), pi * h * h, 1e-15);
  // Polar caps beyond x_end: the whole slice is inert.
  const double x = 0.5 * (bed.x_end + bed.radius);
  EXPECT_NEAR(inert_area(bed, x), bed_area(bed, x), 1e-15);
}

TEST(Geometry, PassPeriodTwoPassesPerTurnAtHalfFill) {
  const Bed bed = make_bed(0.07, 0.5);
  const double omega = 1.5;
  for (double x : {0.0, 0.03, 0.06})
    EXPECT_NEAR(rotation_pass_period(bed, x, omega), pi / omega, 1e-12);
}

TEST(Geometry, PerfectSegregationIndexClosedFormAtHalfFill) {
  // ξ³ − 3ξ + 1 = 0 → ξ = 2cos(4π/9); I = ¾(1 − ξ²)² − 3(ξ²/2 − ξ⁴/4) ≈ 0.40998.
  const double xi = 2.0 * std::cos(4.0 * pi / 9.0);
  const double expected = 0.75 * std::pow(1 - xi * xi, 2) - 3.0 * (xi * xi / 2 - std::pow(xi, 4) / 4);
  EXPECT_NEAR(perfect_segregation_index(make_bed(0.07, 0.5), 0.5), expected, 1e-12);
  EXPECT_NEAR(expected, 0.41, 0.001);
}

RC_GTEST_PROP(Geometry, PerfectSegregationIndexInUnitInterval, ()) {
  const double fill = *rc::gen::map(rc::gen::inRange(5, 95), [](int k) { return k / 100.0; });
  const double phi = *rc::gen::map(rc::gen::inRange(5, 95), [](int k) { return k / 100.0; });
  const double i = perfect_segregation_index(make_bed(0.07, fill), phi);
  RC_ASSERT(i > 0.0);
  RC_ASSERT(i < 1.0);
}

TEST(Geometry, BadInputNamesKeyValueAndRange) {
  try {
    make_bed(0.07, 1.2);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fill = 1.2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_bed(-1.0, 0.3), std::invalid_argument);
  EXPECT_THROW(perfect_segregation_index(make_bed(0.07, 0.3), 0.0), std::invalid_argument);
}
