// Outputs: the prediction's HDF5 file reads back, is complete, and a failed write leaves nothing
// that looks finished; the Kramers–Moyal drift against its closed form.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <filesystem>

#include "reduced/closure.hpp"
#include "reduced/output.hpp"
#include "reduced/prediction.hpp"

using namespace reduced;

namespace {
double read_attribute(hid_t file, const char* name) {
  double v = NAN;
  const hid_t a = H5Aopen(file, name, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}
}  // namespace

TEST(Output, PredictionFileReadsBack) {
  const Bed bed = make_bed(0.07, 0.3);
  PredictionSettings s;
  s.cells = 60;
  const Prediction p = predict(bed, closure_transport(bed, ClosureParameters{}), 0.5, s);
  const auto path = (std::filesystem::temp_directory_path() / "tumbler_reduced_output_test.h5").string();
  write_prediction_hdf5(path, p, bed, 0.5, {{"source", "closure"}});
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_DOUBLE_EQ(read_attribute(file, "I_inf"), p.index_final);
  EXPECT_DOUBLE_EQ(read_attribute(file, "t_half_s"), p.t_half);
  // The run files' layout: one profile group per sample, t = 0 first, the final state last.
  H5G_info_t info{};
  const hid_t prof = H5Gopen2(file, "/profiles", H5P_DEFAULT);
  H5Gget_info(prof, &info);
  const std::size_t groups = info.nlinks;
  H5Gclose(prof);
  EXPECT_EQ(groups, p.transient.times.size());
  auto read_vector = [&](const std::string& name) {
    const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(set);
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(set);
    return v;
  };
  char last[32];
  std::snprintf(last, sizeof last, "/profiles/%06zu/c_large", groups - 1);
  EXPECT_EQ(read_vector(last), p.transient.final_state);
  EXPECT_EQ(read_vector("/profiles/000000/c_large"), std::vector<double>(60, 0.5));
  EXPECT_EQ(read_vector("/series/segregation_index"), p.transient.index);
  EXPECT_EQ(read_vector("/series/time"), p.transient.times);
  H5Fclose(file);
  std::filesystem::remove(path);
}

TEST(Output, FailedWriteLeavesNoFinishedFile) {
  const Bed bed = make_bed(0.07, 0.3);
  Prediction p;
  const std::string path = "/nonexistent-dir-for-tumbler/out.h5";
  EXPECT_THROW(write_prediction_hdf5(path, p, bed, 0.5, {}), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(write_text_atomically("/nonexistent-dir-for-tumbler/x.csv", "a"), std::runtime_error);
}

TEST(KramersMoyal, EffectiveDriftMatchesClosedForm) {
  // μ = 0, D_L = r D_S = r D(x): v_eff = −(r − 1)(A D)′/A.
  const Bed bed = make_bed(0.07, 0.4);
  const double r = 2.5, d0 = 1e-6, xe = bed.x_end;
  Transport t;
  t.drift = [](double) { return 0.0; };
  t.diffusivity_small = [=](double x) { return d0 * (1.0 + 0.3 * x / xe); };
  t.diffusivity_large = [=](double x) { return r * d0 * (1.0 + 0.3 * x / xe); };
  t.kramers_moyal = true;
  for (double xi : {-0.7, -0.2, 0.1, 0.5, 0.8}) {
    const double x = xi * xe, h = 1e-4 * xe;
    auto ad = [&](double y) { return active_area(bed, y) * d0 * (1.0 + 0.3 * y / xe); };
    // Richardson-extrapolated central difference as the independent derivative.
    const double d1 = (ad(x + h) - ad(x - h)) / (2 * h), d2 = (ad(x + 2 * h) - ad(x - 2 * h)) / (4 * h);
    const double expected = -(r - 1.0) * (4.0 * d1 - d2) / 3.0 / active_area(bed, x);
    EXPECT_NEAR(effective_drift(bed, t, x), expected, 1e-6 * std::fabs(expected)) << xi;
  }
  t.kramers_moyal = false;
  EXPECT_EQ(effective_drift(bed, t, 0.3 * xe), 0.0);
}
