// Block means and standard errors (dem/analysis/observables.hpp), the comparison of two series, and
// the option checks of `tumbler compare-lammps` (dem/peers/compare_lammps.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/peers/compare_lammps.hpp"
#include "dem/analysis/observables.hpp"

namespace {

TEST(BlockMean, ByHand) {
  // t = 0 … 9, v = t; two blocks [0, 5) and [5, 10): means 2 and 7.
  std::vector<double> t, v;
  for (int i = 0; i < 10; ++i) t.push_back(i), v.push_back(i);
  const auto b = dem::block_mean(t, v, 0, 10, 2);
  ASSERT_TRUE(b.valid);
  EXPECT_DOUBLE_EQ(b.mean, 4.5);
  // sd of {2, 7} = 5/√2, se = sd/√2 = 2.5
  EXPECT_DOUBLE_EQ(b.se, 2.5);
  EXPECT_EQ(b.samples, 10u);
  // The window drops the samples outside it: [2, 8) in 3 blocks: {2,3}, {4,5}, {6,7}.
  const auto w = dem::block_mean(t, v, 2, 8, 3);
  EXPECT_DOUBLE_EQ(w.mean, 4.5);
  EXPECT_DOUBLE_EQ(w.se, 2.0 / std::sqrt(3.0));
  EXPECT_EQ(w.samples, 6u);
  // NaN samples are skipped and counted; the block mean uses the rest.
  v[3] = NAN;
  const auto n = dem::block_mean(t, v, 2, 8, 3);
  EXPECT_EQ(n.skipped, 1u);
  EXPECT_DOUBLE_EQ(n.mean, (2.0 + 4.5 + 6.5) / 3);
  // A block of NaNs only: invalid.
  v[2] = NAN;
  EXPECT_FALSE(dem::block_mean(t, v, 2, 8, 3).valid);
  EXPECT_THROW(dem::block_mean(t, v, 0, 10, 1), std::invalid_argument);
}

TEST(BlockMean, DifferenceInCombinedSe) {
  dem::BlockMean a, b;
  a.valid = b.valid = true;
  a.mean = 10, a.se = 3, b.mean = 6, b.se = 4;
  EXPECT_DOUBLE_EQ(dem::difference_in_se(a, b), 0.8);
  EXPECT_DOUBLE_EQ(dem::difference_in_se(b, a), -0.8);
  b.mean = 10;
  EXPECT_EQ(dem::difference_in_se(a, b), 0.0);
  b.valid = false;
  EXPECT_TRUE(std::isnan(dem::difference_in_se(a, b)));
}

TEST(CompareSeries, IdenticalSeriesDifferByZeroAndShiftedOnesByTheShift) {
  dem::ObservableSeries s;
  for (int k = 0; k <= 100; ++k) {
    s.t.push_back(0.01 * k);
    dem::TumblerObservables o;
    o.ke_translational = 1e-3 * (1 + 0.1 * std::sin(k));
    o.ke_rotational = 1e-4;
    o.angle_deg = 30 + std::cos(0.7 * k);
    o.centroid_angle_deg = 31;
    o.surface_velocity = 0.1;
    o.flowing_layer = 0.005 + 0.001 * std::sin(1.3 * k);
    s.obs.push_back(o);
    s.atoms.push_back(4330);
  }
  dem::CompareLammpsOptions opt;
  opt.lammps_dump = std::string(1, 'x');
  const auto same = dem::compare_series(s, s, opt);
  ASSERT_EQ(same.size(), dem::observable_list().size());
  for (const auto& r : same) {
    SCOPED_TRACE(r.key);
    EXPECT_TRUE(r.ours.valid);
    EXPECT_EQ(r.difference, 0.0);
    EXPECT_EQ(r.difference_in_se, 0.0);
  }
  auto shifted = s;
  for (auto& o : shifted.obs) o.angle_deg += 2.0;
  const auto d = dem::compare_series(shifted, s, opt);
  EXPECT_NEAR(d[2].difference, 2.0, 1e-12);
  EXPECT_EQ(d[2].key, "angle_of_repose_deg");
  EXPECT_NEAR(d[2].difference_in_se, 2.0 / std::hypot(d[2].ours.se, d[2].lammps.se), 1e-9);
  // The window [0.2, 1) s: 80 samples.
  EXPECT_EQ(d[2].ours.samples, 80u);
}

// The message of validate()'s error, or "(no error)".
std::string error_of(const dem::CompareLammpsOptions& o) {
  try {
    dem::validate(o, 2e-6);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CompareLammpsOptions, EachBadValueIsNamedWithItsRange) {
  // (std::string values, not literals: GCC 12 warns falsely (-Wrestrict) on assigning a literal.)
  const std::string dump_name(1, 'x'), a(1, 'a'), b(1, 'b');
  dem::CompareLammpsOptions o;
  o.lammps_dump = dump_name;
  EXPECT_EQ(error_of(o), "(no error)");
  auto with = [&](auto change) {
    auto c = o;
    change(c);
    return error_of(c);
  };
  auto has = [](const std::string& e, const std::string& part) {
    return e.find(part) != std::string::npos ? ::testing::AssertionSuccess()
                                             : ::testing::AssertionFailure() << "'" << e << "' lacks '" << part << "'";
  };
  EXPECT_TRUE(has(with([](auto& c) { c.duration = -1; }), "--duration = -1: must be in (0, 1000] s"));
  EXPECT_TRUE(has(with([](auto& c) { c.every = 3e-6; }), "--every = 3e-06: must be a whole number of time steps"));
  EXPECT_TRUE(has(with([](auto& c) { c.duration = 1.005, c.every = 0.01; }), "--duration = 1.005: must be a whole multiple of --every"));
  EXPECT_TRUE(has(with([](auto& c) { c.print_every = 0.015; }), "--print-every = 0.015: must be a whole multiple"));
  EXPECT_TRUE(has(with([](auto& c) { c.window_start = 1.0; }), "--window-start = 1: must be in [0, --duration = 1) s"));
  EXPECT_TRUE(has(with([](auto& c) { c.window_end = 2.0; }), "--window-end = 2: must be in (--window-start = 0.2, --duration = 1] s"));
  EXPECT_TRUE(has(with([](auto& c) { c.blocks = 1; }), "--blocks = 1: must be in [2, 1000]"));
  EXPECT_TRUE(has(with([](auto& c) { c.blocks = 100; }), "--blocks = 100: leaves blocks shorter than --every"));
  EXPECT_TRUE(has(with([](auto& c) { c.threads = 0; }), "--threads = 0: must be in [1, 256]"));
  EXPECT_TRUE(has(with([](auto& c) { c.lammps_dump.clear(); }), "--lammps-dump: required"));
  EXPECT_TRUE(has(with([&](auto& c) { c.ours_dump = a, c.write_dump = b; }), "--ours-dump and --write-dump"));
}

}  // namespace
