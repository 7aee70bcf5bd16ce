// The agreement study's settings file and the DEM half time (app/agreement_settings.cpp,
// app/dem_result.cpp): the shipped settings read back with the values docs/agreement.md states;
// bad values are refused naming the file, key, value and allowed range; settings that contradict
// the DEM's fixed windows are refused; t_half is where the running mean first reaches I_inf/2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "agreement_settings.hpp"
#include "dem_result.hpp"

namespace {
std::string shipped() {
  std::ifstream f(app::default_agreement_settings_path());
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
std::string write_temp(const std::string& text) {
  const std::string p = (std::filesystem::temp_directory_path() / "agreement_settings_test.toml").string();
  std::ofstream(p) << text;
  return p;
}
std::string error_of(const std::string& text) {
  try {
    app::read_agreement_settings(write_temp(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
std::string replaced(std::string s, const std::string& a, const std::string& b) {
  const auto k = s.find(a);
  EXPECT_NE(k, std::string::npos) << a;
  return k == std::string::npos ? s : s.replace(k, a.size(), b);
}
}  // namespace

TEST(AgreementSettings, ShippedFileReadsBack) {
  const auto s = app::read_agreement_settings(app::default_agreement_settings_path());
  EXPECT_EQ(s.cells, 200);
  EXPECT_DOUBLE_EQ(s.rel_tol, 1e-6);
  EXPECT_DOUBLE_EQ(s.abs_tol, 1e-9);
  EXPECT_TRUE(s.achieved_fill);
  EXPECT_DOUBLE_EQ(s.early_from_s, 2.0);
  EXPECT_DOUBLE_EQ(s.early_to_s, 6.0);
  EXPECT_DOUBLE_EQ(s.late_from_turns, 3.0);
  EXPECT_DOUBLE_EQ(s.t_half_smoothing_s, 2.0);
  EXPECT_EQ(s.uncertainty_samples, 64);
  EXPECT_EQ(s.uncertainty_seed, 1);
}

TEST(AgreementSettings, BadValuesNameKeyValueAndRange) {
  const std::string base = shipped();
  std::string e = error_of(replaced(base, "cells = 200", "cells = 3"));
  EXPECT_NE(e.find("[reduced] cells = 3 is out of range: allowed [10, 5000]"), std::string::npos) << e;
  e = error_of(replaced(base, "samples = 64", "samples = 1"));
  EXPECT_NE(e.find("[uncertainty] samples = 1 is out of range: allowed [2, 10000]"), std::string::npos) << e;
  e = error_of(replaced(base, "fill = \"achieved\"", "fill = \"nominal\""));
  EXPECT_NE(e.find("[reduced] fill = \"nominal\" is not allowed"), std::string::npos) << e;
  e = error_of(replaced(base, "rel_tol = 1e-6\n", ""));
  EXPECT_NE(e.find("[reduced] rel_tol is missing"), std::string::npos) << e;
  // The windows are fixed in the DEM: a settings file that says otherwise is refused.
  e = error_of(replaced(base, "early_to_s = 6.0", "early_to_s = 5.0"));
  EXPECT_NE(e.find("early_to_s = 5 differs from the DEM's fixed value 6"), std::string::npos) << e;
}

TEST(DemHalfTime, FirstTimeTheRunningMeanReachesHalf) {
  // I = I_inf (1 - exp(-t/tau)): without smoothing t_half = tau ln 2 (to one sample).
  const double tau = 5.0, i_inf = -0.3, dt = 0.01;
  std::vector<double> t, I;
  for (int k = 0; k <= 6000; ++k) {
    t.push_back(k * dt);
    I.push_back(i_inf * (1 - std::exp(-t.back() / tau)));
  }
  EXPECT_NEAR(app::dem_half_time(t, I, i_inf, 0.0), tau * std::log(2.0), dt);
  // A trailing mean over w lags a smooth curve by about w/2.
  EXPECT_NEAR(app::dem_half_time(t, I, i_inf, 2.0), tau * std::log(2.0) + 1.0, 0.05);
  EXPECT_TRUE(std::isnan(app::dem_half_time(t, I, 0.0, 2.0)));
  EXPECT_TRUE(std::isnan(app::dem_half_time(t, I, -0.9, 2.0)));  // never reaches -0.45
}
