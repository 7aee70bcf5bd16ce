// Drift tables: CSV and HDF5 readers, validation messages, interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "reduced/drift_table.hpp"

using namespace reduced;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tumbler_reduced_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
           "_" + name))
      .string();
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

const char* kHeader =
    "x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s\n";

std::string error_of(const std::string& path) {
  try {
    read_drift_csv(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DriftTable, ReadsCsvAndDefaultsSpeciesPeriods) {
  const auto p = write("ok.csv", std::string(kHeader) +
                                     "-0.05,1e-4,-2e-4,1e-6,2e-6,2.0\n0,0,0,1e-6,2e-6,2.1\n"
                                     "0.05,-1e-4,2e-4,1e-6,2e-6,2.0\n");
  const DriftTable t = read_drift_csv(p);
  ASSERT_EQ(t.x_m.size(), 3u);
  EXPECT_DOUBLE_EQ(t.mean_dx_large_m[2], 2e-4);
  EXPECT_DOUBLE_EQ(t.pass_period_small_s[1], 2.1);
  EXPECT_DOUBLE_EQ(t.pass_period_large_s[1], 2.1);
  const auto s = interpolated_passes(t);
  EXPECT_NEAR(s(0.05).mean_large, 2e-4, 1e-18);   // nodes reproduced
  EXPECT_NEAR(s(0.2).mean_large, 2e-4, 1e-18);    // end value held
  std::remove(p.c_str());
}

TEST(DriftTable, ErrorsNameColumnValueAndRange) {
  const auto missing = write("missing.csv",
                             "x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,pass_period_s\n"
                             "0,0,0,1,1\n0.1,0,0,1,1\n");
  EXPECT_NE(error_of(missing).find("var_dx_large_m2"), std::string::npos) << error_of(missing);
  const auto misnamed = write("misnamed.csv", std::string(kHeader).replace(0, 3, "xm") + "0,0,0,1,1,1\n");
  EXPECT_NE(error_of(misnamed).find("x_m"), std::string::npos) << error_of(misnamed);
  const auto order = write("order.csv", std::string(kHeader) + "0.1,0,0,1,1,1\n0.05,0,0,1,1,1\n");
  EXPECT_NE(error_of(order).find("x_m row 2 = 0.05"), std::string::npos) << error_of(order);
  const auto variance = write("var.csv", std::string(kHeader) + "0,0,0,1,1,1\n0.1,0,0,-3e-6,1,1\n");
  const std::string ve = error_of(variance);
  EXPECT_NE(ve.find("var_dx_small_m2 row 2 = -3e-06"), std::string::npos) << ve;
  EXPECT_NE(ve.find(">= 0"), std::string::npos) << ve;
  const auto period = write("period.csv", std::string(kHeader) + "0,0,0,1,1,0\n0.1,0,0,1,1,1\n");
  EXPECT_NE(error_of(period).find("pass_period_small_s row 1 = 0"), std::string::npos)
      << error_of(period);
  const auto text = write("text.csv", std::string(kHeader) + "0,0,abc,1,1,1\n0.1,0,0,1,1,1\n");
  EXPECT_NE(error_of(text).find("mean_dx_large_m = 'abc'"), std::string::npos) << error_of(text);
  for (const auto& p : {missing, misnamed, order, variance, period, text}) std::remove(p.c_str());
}

TEST(DriftTable, HdfRoundTripAndMissingDataset) {
  DriftTable t;
  t.x_m = {0.0, 0.02, 0.04};
  t.mean_dx_small_m = {0.0, 1e-4, 2e-4};
  t.mean_dx_large_m = {0.0, -1e-4, -3e-4};
  t.var_dx_small_m2 = {1e-6, 1e-6, 2e-6};
  t.var_dx_large_m2 = {2e-6, 2e-6, 3e-6};
  t.pass_period_small_s = {2.0, 2.0, 2.5};
  t.pass_period_large_s = {1.9, 2.0, 2.4};
  t.n_small = {10, 20, 30};
  t.n_large = {11, 21, 31};
  const std::string p = temp_path("drift.h5");
  write_drift_hdf5(t, p);
  EXPECT_FALSE(std::filesystem::exists(p + ".partial"));
  const DriftTable r = read_drift_hdf5(p);
  EXPECT_EQ(r.x_m, t.x_m);
  EXPECT_EQ(r.mean_dx_large_m, t.mean_dx_large_m);
  EXPECT_EQ(r.pass_period_large_s, t.pass_period_large_s);
  EXPECT_EQ(r.n_large, t.n_large);
  // A half table (x >= 0) is mirrored: means odd, variances and periods even.
  const auto s = interpolated_passes(r);
  EXPECT_NEAR(s(-0.02).mean_small, -1e-4, 1e-18);
  EXPECT_NEAR(s(-0.04).var_large, 3e-6, 1e-18);
  EXPECT_NEAR(s(-0.02).period_large, 2.0, 1e-15);
  std::remove(p.c_str());
  const std::string csv = temp_path("drift.csv");
  write_drift_csv(t, csv);
  const DriftTable c = read_drift_csv(csv);
  EXPECT_EQ(c.var_dx_small_m2, t.var_dx_small_m2);
  std::remove(csv.c_str());
  EXPECT_THROW(read_drift_hdf5(temp_path("does-not-exist.h5")), std::runtime_error);
}

TEST(DriftTable, Hdf5GroupIsSelectable) {
  // The DEM run file holds /drift, /drift_early and /drift_late: each is read by its name.
  DriftTable t;
  t.x_m = {0.0, 0.02, 0.04};
  t.mean_dx_small_m = {0, 1e-4, 2e-4};
  t.mean_dx_large_m = {0, -1e-4, -3e-4};
  t.var_dx_small_m2 = t.var_dx_large_m2 = {1e-6, 2e-6, 3e-6};
  t.pass_period_small_s = t.pass_period_large_s = {2, 2, 2};
  const std::string p = temp_path("drift_late.h5");
  write_drift_hdf5(t, p, "drift_late");
  const DriftTable r = read_drift_table(p, "drift_late");
  EXPECT_EQ(r.mean_dx_large_m, t.mean_dx_large_m);
  EXPECT_NE(r.origin.find(":/drift_late"), std::string::npos);
  try {
    read_drift_table(p);  // the default group /drift is not in this file
    ADD_FAILURE() << "read /drift from a file without it";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("group /drift is missing"), std::string::npos) << e.what();
  }
  try {
    read_drift_table(p, "drift/early");
    ADD_FAILURE() << "accepted a group path";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drift group = 'drift/early'"), std::string::npos) << e.what();
  }
  std::remove(p.c_str());
}

TEST(DriftTable, SteffenInterpolationKeepsVarianceBetweenNeighbours) {
  DriftTable t;
  t.x_m = {-0.05, -0.02, 0.0, 0.01, 0.05};
  t.mean_dx_small_m = t.mean_dx_large_m = {0, 0, 0, 0, 0};
  t.var_dx_small_m2 = {1e-6, 0.0, 5e-6, 0.0, 1e-6};
  t.var_dx_large_m2 = t.var_dx_small_m2;
  t.pass_period_small_s = t.pass_period_large_s = {1, 1, 1, 1, 1};
  const auto s = interpolated_passes(t);
  for (int k = 0; k <= 1000; ++k) {
    const double x = -0.05 + 0.1 * k / 1000.0;
    EXPECT_GE(s(x).var_small, 0.0) << x;
  }
}

#include "reduced/closure.hpp"
#include "closure_table.hpp"
#include "reduced/prediction.hpp"

// A table sampled from the closure must predict what the closure predicts (up to interpolation).
TEST(DriftTable, TableSampledFromClosurePredictsLikeTheClosure) {
  const Bed bed = make_bed(0.07, 0.3);
  const ClosureParameters p;
  const DriftTable t = closure_table(bed, 81, 1.0 - 1e-6);
  PredictionSettings fast;
  fast.cells = 100;
  fast.keep_profiles = false;
  const Prediction from_closure = predict(bed, closure_transport(bed, p), 0.5, fast);
  const Prediction from_table =
      predict(bed, transport_from_passes(interpolated_passes(t)), 0.5, fast);
  EXPECT_EQ(from_table.pattern, from_closure.pattern);
  EXPECT_NEAR(from_table.index_final, from_closure.index_final, 2e-3);
  EXPECT_NEAR(from_table.t_half / from_closure.t_half, 1.0, 2e-2);
}
