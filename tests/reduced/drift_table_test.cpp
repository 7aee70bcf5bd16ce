// Drift tables: CSV and HDF5 readers, validation messages, interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "h5/h5.hpp"
#include "reduced/drift_table.hpp"
#include "reduced/geometry.hpp"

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
  EXPECT_NE(error_of(text).find("text.csv:2: column mean_dx_large_m row 1 = 'abc' is not a plain decimal"),
            std::string::npos) << error_of(text);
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

// strtod takes hexadecimal, inf and nan; a drift table is written in plain decimals only, so
// anything else is a damaged or hand-edited file, refused with line, column, row and value.
TEST(DriftTable, RefusesNumbersThatAreNotPlainDecimal) {
  const std::string good = std::string(kHeader) + "# comment\n0,0,0,1e-6,1e-6,2\n0.01,3e-4,-1e-4,1e-6,1e-6,2\n";
  for (const char* bad : {"0x1p-20", "0x10", "inf", "-inf", "nan", "NaN", "Infinity", "1e", "1_0", "--1", "1.2.3",
                          "1e400", "-1e999", "٣", "\xef\xbc\x91"}) {
    SCOPED_TRACE(bad);
    std::string text = good;
    text.replace(text.rfind("3e-4"), 4, bad);  // mean_dx_small_m of the second row, on line 4
    const std::string file = write("notdecimal.csv", text);
    const std::string e = error_of(file);
    std::remove(file.c_str());
    EXPECT_NE(e.find("notdecimal.csv:4: column mean_dx_small_m row 2 = '" + std::string(bad) + "'"), std::string::npos)
        << e;
    EXPECT_TRUE(e.find("not a plain decimal") != std::string::npos || e.find("beyond the largest double") != std::string::npos)
        << e;
  }
  // An embedded NUL ends strtod's number, not the field.
  std::string nul = good;
  nul.insert(nul.rfind("3e-4") + 4, std::string(1, '\0') + "7");
  EXPECT_NE(error_of(write("nul.csv", nul)).find("= '3e-4\\x007' is not a plain decimal"), std::string::npos)
      << error_of(write("nul.csv", nul));
  // Every plain form is still read: signs, no leading digit, no fraction, exponents, -0, padding.
  std::string plain = good;
  plain.replace(plain.rfind("3e-4"), 4, " +.5E-4 ");
  plain.replace(plain.find("0,0,0"), 5, "-0,0.,-0.0");
  const DriftTable t = read_drift_csv(write("plain.csv", plain));
  EXPECT_EQ(t.mean_dx_small_m[1], 0.5e-4);
  EXPECT_EQ(t.lines, (std::vector<int>{3, 4}));
}

DriftTable small_table() {
  DriftTable t;
  t.x_m = {0.0, 0.02, 0.04};
  t.mean_dx_small_m = {0.0, 1e-4, 2e-4};
  t.mean_dx_large_m = {0.0, -1e-4, -3e-4};
  t.var_dx_small_m2 = t.var_dx_large_m2 = {1e-6, 2e-6, 3e-6};
  t.pass_period_small_s = t.pass_period_large_s = {2, 2, 2};
  t.n_small = t.n_large = {10, 20, 30};
  return t;
}

std::string fits_error(const DriftTable& t, double radius) {
  try {
    check_fits(t, make_bed(radius, 0.3));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A pass cannot move a particle further than the tumbler's diameter 2R, nor spread it more.
TEST(DriftTable, RefusesDriftOrSpreadBeyondTheTumblersDiameter) {
  DriftTable t = small_table();
  t.origin = "t.csv";
  EXPECT_EQ(fits_error(t, 0.07), "");  // the valid table fits
  t.mean_dx_large_m[2] = -0.14;        // exactly 2R: still possible
  EXPECT_EQ(fits_error(t, 0.07), "");
  t.mean_dx_large_m[2] = -0.15;
  const std::string drift = fits_error(t, 0.07);
  EXPECT_NE(drift.find("t.csv: column mean_dx_large_m row 3 = -0.15 m is out of range: |mean_dx_large_m| must be <= "
                       "the diameter 2R = 0.14 m"),
            std::string::npos)
      << drift;
  t = small_table();
  t.origin = "t.csv";
  t.var_dx_small_m2[1] = 0.02;  // rms 0.141 m > 2R
  const std::string spread = fits_error(t, 0.07);
  EXPECT_NE(spread.find("column var_dx_small_m2 row 2 = 0.02 m^2 is out of range: var_dx_small_m2 must be in [0, "
                        "(2R)^2] = 0.0196 m^2"),
            std::string::npos)
      << spread;
  t.var_dx_small_m2[1] = 0.0196;
  EXPECT_EQ(fits_error(t, 0.07), "");
  // The HDF5 reader's tables go through the same check, named by file and group.
  t.var_dx_small_m2[1] = 0.02;
  const std::string p = temp_path("wide.h5");
  write_drift_hdf5(t, p);
  const std::string h5 = fits_error(read_drift_table(p), 0.07);
  EXPECT_NE(h5.find("wide.h5:/drift: column var_dx_small_m2 row 2 = 0.02"), std::string::npos) << h5;
  std::remove(p.c_str());
  // A CSV table's message names the line.
  const auto csv = write("far.csv", std::string(kHeader) + "0,0,0,1e-6,1e-6,2\n\n0.01,0.5,0,1e-6,1e-6,2\n");
  const std::string line = fits_error(read_drift_csv(csv), 0.07);
  EXPECT_NE(line.find("far.csv:4: column mean_dx_small_m row 2 = 0.5 m"), std::string::npos) << line;
  std::remove(csv.c_str());
}

TEST(DriftTable, RefusesCountsThatAreNegativeOrNotWhole) {
  const std::string header = "x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s,"
                             "n_small,n_large\n";
  EXPECT_NO_THROW(read_drift_csv(write("n.csv", header + "0,0,0,1e-6,1e-6,2,10,12\n0.01,0,0,1e-6,1e-6,2,0,3\n")));
  const std::string neg = error_of(write("n.csv", header + "0,0,0,1e-6,1e-6,2,10,12\n0.01,0,0,1e-6,1e-6,2,-1,3\n"));
  EXPECT_NE(neg.find("n.csv:3: column n_small row 2 = -1 is out of range: must be a whole number in [0, 2^53]"),
            std::string::npos)
      << neg;
  const std::string half = error_of(write("n.csv", header + "0,0,0,1e-6,1e-6,2,10,12.5\n0.01,0,0,1e-6,1e-6,2,1,3\n"));
  EXPECT_NE(half.find("column n_large row 1 = 12.5 is out of range"), std::string::npos) << half;
}

// A damaged or foreign HDF5 table (written here without our writer, which would refuse it): the
// reader applies the CSV reader's checks, naming file, group, column and row.
TEST(DriftTable, Hdf5ReaderRefusesWhatTheCsvReaderRefuses) {
  const std::string p = temp_path("hostile.h5");
  auto write_hostile = [&](const std::string& column, std::vector<double> values) {
    DriftTable t = small_table();
    const h5::Handle file = h5::create_file(p);
    const h5::Handle g = h5::create_group(file.get(), "drift");
    for (const auto& [name, col] : std::vector<std::pair<std::string, std::vector<double>>>{
             {"x_m", t.x_m}, {"mean_dx_small_m", t.mean_dx_small_m}, {"mean_dx_large_m", t.mean_dx_large_m},
             {"var_dx_small_m2", t.var_dx_small_m2}, {"var_dx_large_m2", t.var_dx_large_m2},
             {"pass_period_s", t.pass_period_small_s}, {"n_small", t.n_small}, {"n_large", t.n_large}})
      h5::write_fixed(g.get(), name, name == column ? values : col);
  };
  auto error = [&] {
    try {
      check_fits(read_drift_hdf5(p), make_bed(0.07, 0.3));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  write_hostile("", {});
  EXPECT_EQ(error(), "");  // the valid table is read
  write_hostile("n_large", {10, -4, 30});
  EXPECT_NE(error().find("hostile.h5:/drift: column n_large row 2 = -4 is out of range"), std::string::npos) << error();
  write_hostile("mean_dx_small_m", {0, NAN, 0});
  EXPECT_NE(error().find("column mean_dx_small_m row 2 = nan is out of range: must be finite"), std::string::npos)
      << error();
  write_hostile("var_dx_large_m2", {1e-6, 1e-6, -INFINITY});
  EXPECT_NE(error().find("column var_dx_large_m2 row 3 = -inf is out of range"), std::string::npos) << error();
  write_hostile("mean_dx_large_m", {0, 0.3, 0});
  EXPECT_NE(error().find("column mean_dx_large_m row 2 = 0.3 m is out of range: |mean_dx_large_m| must be <= the "
                         "diameter 2R = 0.14 m"),
            std::string::npos)
      << error();
  std::remove(p.c_str());
}

// What made the splines return NaN (found by the fuzz driver, tests/fuzz): a pass period of
// 1e308 s, and rows so close (1e-300 m) that the slopes overflow. Both are refused, naming the row.
TEST(DriftTable, RefusesWhatWouldMakeTheInterpolationOverflow) {
  const auto period = write("period.csv", std::string(kHeader) + "0,0,0,1e-6,1e-6,2\n0.01,0,0,1e-6,1e-6,1e308\n");
  EXPECT_NE(error_of(period).find("period.csv:3: column pass_period_small_s row 2 = 1e+308 is out of range: must be in "
                                  "(0, 1e+06] s"),
            std::string::npos)
      << error_of(period);
  const auto close = write("close.csv", std::string(kHeader) + "-0.01,0,0,1e-6,1e-6,2\n0,0,0,1e-6,1e-6,2\n"
                                                               "1e-300,1e-3,0,1e-6,1e-6,2\n0.01,1e-3,0,1e-6,1e-6,2\n");
  EXPECT_NE(error_of(close).find("close.csv:4: column x_m row 3 = 1e-300 is out of range: x_m must increase from row "
                                 "to row, by at least 1e-09 m (previous row 0)"),
            std::string::npos)
      << error_of(close);
  // A half table is mirrored: a first row at 1e-300 would sit 2e-300 from its own mirror image.
  const auto half = write("half.csv", std::string(kHeader) + "1e-300,0,0,1e-6,1e-6,2\n0.01,1e-3,0,1e-6,1e-6,2\n");
  EXPECT_NE(error_of(half).find("half.csv:2: column x_m row 1 = 1e-300 is out of range: a table with x_m >= 0"),
            std::string::npos)
      << error_of(half);
  // Rows a micrometre apart and periods of days are still read.
  const auto fine = write("fine.csv", std::string(kHeader) + "0,0,0,1e-6,1e-6,2\n1e-6,1e-3,0,1e-6,1e-6,1e5\n");
  const auto s = interpolated_passes(read_drift_csv(fine));
  EXPECT_TRUE(std::isfinite(s(5e-7).mean_small) && std::isfinite(s(-5e-7).period_large));
  for (const auto& p : {period, close, half, fine}) std::remove(p.c_str());
}

// /dev/zero or an endless pipe given as a table: refused after 8 MiB, not read into memory.
TEST(DriftTable, StopsReadingAnEndlessFile) {
  const std::string e = error_of("/dev/zero");
  EXPECT_NE(e.find("/dev/zero: longer than 8 MiB: not a drift table"), std::string::npos) << e;
}
