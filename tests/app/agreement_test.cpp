// The agreement study's settings file, the DEM half time and the criteria (pipeline/): the shipped settings read back with the values docs/agreement.md states;
// bad values are refused naming the file, key, value and allowed range; settings that contradict
// the DEM's fixed windows are refused; t_half is where the running mean first reaches I_inf/2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline/agreement_settings.hpp"
#include "pipeline/agreement.hpp"
#include "pipeline/dem_result.hpp"

namespace {
std::string shipped() {
  std::ifstream f(pipeline::default_agreement_settings_path());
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
    pipeline::read_agreement_settings(write_temp(text));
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
  const auto s = pipeline::read_agreement_settings(pipeline::default_agreement_settings_path());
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
  EXPECT_DOUBLE_EQ(s.di_floor, 0.03);
  EXPECT_DOUBLE_EQ(s.di_share, 0.25);
  EXPECT_DOUBLE_EQ(s.ratio_tolerance, 2.0);
  EXPECT_DOUBLE_EQ(s.persistence_average_s, 2.0);
  EXPECT_DOUBLE_EQ(s.max_time_share, 0.2);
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
  e = error_of(replaced(base, "baselines = [\"persistence\", \"constant\"]", "baselines = [\"persistence\"]"));
  EXPECT_NE(e.find("[skill] baselines must be [\"persistence\", \"constant\"]"), std::string::npos) << e;
  e = error_of(replaced(replaced(base, "di_floor = 0.03", "di_floor = 0"), "di_share = 0.25", "di_share = 0"));
  EXPECT_NE(e.find("di_floor and di_share are both 0"), std::string::npos) << e;
}

TEST(DemHalfTime, FirstTimeTheRunningMeanReachesHalf) {
  // I = I_inf (1 - exp(-t/tau)): without smoothing t_half = tau ln 2 (to one sample).
  const double tau = 5.0, i_inf = -0.3, dt = 0.01;
  std::vector<double> t, I;
  for (int k = 0; k <= 6000; ++k) {
    t.push_back(k * dt);
    I.push_back(i_inf * (1 - std::exp(-t.back() / tau)));
  }
  EXPECT_NEAR(pipeline::dem_half_time(t, I, i_inf, 0.0), tau * std::log(2.0), dt);
  // A trailing mean over w lags a smooth curve by about w/2.
  EXPECT_NEAR(pipeline::dem_half_time(t, I, i_inf, 2.0), tau * std::log(2.0) + 1.0, 0.05);
  EXPECT_TRUE(std::isnan(pipeline::dem_half_time(t, I, 0.0, 2.0)));
  EXPECT_TRUE(std::isnan(pipeline::dem_half_time(t, I, -0.9, 2.0)));  // never reaches -0.45
}

namespace {
// A settled run whose I_inf is given, and one window's comparison with a prediction off by dI.
pipeline::RunRecord settled_run(double i_inf, double d_index, double index_at_window_end, double t_settle,
                                const pipeline::AgreementSettings& s) {
  pipeline::RunRecord r;
  r.dem.settled.settled = true;
  r.dem.settled.i_inf = i_inf;
  r.dem.t = {0.0, t_settle};
  r.dem.index = {0.0, i_inf};
  pipeline::WindowRecord w;
  w.comparison.available = true;
  w.comparison.pattern_agrees = true;
  w.comparison.d_index = d_index;
  w.comparison.half_time_ratio = 1.0;
  w.verdict = pipeline::judge(r.dem, w.comparison, s);
  w.window_end_s = 6.0;
  w.dem_index_at_window_end = index_at_window_end;
  r.windows = {w, w, w};
  return r;
}
}  // namespace

TEST(AgreementCriteria, DeltaIToleranceIsAQuarterOfTheDemsMagnitudeNeverBelowTheFloor) {
  const auto s = pipeline::read_agreement_settings(pipeline::default_agreement_settings_path());
  pipeline::DemResult d;
  d.settled.settled = true;
  pipeline::Comparison c;
  c.available = true;
  c.pattern_agrees = true;
  c.half_time_ratio = 1.5;
  d.settled.i_inf = -0.2;  // tolerance 0.05
  c.d_index = 0.049;
  EXPECT_TRUE(pipeline::judge(d, c, s).agrees());
  c.d_index = -0.051;
  EXPECT_FALSE(pipeline::judge(d, c, s).agrees());
  d.settled.i_inf = 0.06;  // 0.25 * 0.06 = 0.015 < floor 0.03
  c.d_index = 0.029;
  EXPECT_DOUBLE_EQ(pipeline::judge(d, c, s).d_index_tolerance, 0.03);
  EXPECT_TRUE(pipeline::judge(d, c, s).agrees());
  c.d_index = 0.031;
  EXPECT_FALSE(pipeline::judge(d, c, s).agrees());
  // The ratio must lie in [1/2, 2], the pattern must be equal.
  c.d_index = 0.0;
  c.half_time_ratio = 2.01;
  EXPECT_FALSE(pipeline::judge(d, c, s).agrees());
  c.half_time_ratio = 0.5;
  EXPECT_TRUE(pipeline::judge(d, c, s).agrees());
  c.pattern_agrees = false;
  EXPECT_FALSE(pipeline::judge(d, c, s).agrees());
  c.available = false;  // not settled: no verdict
  c.pattern_agrees = true;
  EXPECT_FALSE(pipeline::judge(d, c, s).available);
}

TEST(AgreementCriteria, SkillComparesTheModelWithPersistenceAndALeaveOneOutConstant) {
  const auto s = pipeline::read_agreement_settings(pipeline::default_agreement_settings_path());
  // Three settled runs, I_inf -0.3, -0.1, +0.1; the model is off by 0.02 each time.
  std::vector<pipeline::RunRecord> runs = {settled_run(-0.3, 0.02, -0.05, 100, s),
                                           settled_run(-0.1, -0.02, -0.05, 120, s),
                                           settled_run(+0.1, 0.02, -0.02, 200, s)};
  pipeline::Skill k = pipeline::skill(runs, 0);
  EXPECT_EQ(k.runs, 3u);
  EXPECT_EQ(k.agreeing, 3u);
  EXPECT_NEAR(k.model, 0.02, 1e-15);
  EXPECT_NEAR(k.persistence, (0.25 + 0.05 + 0.12) / 3, 1e-15);
  // Leave one out: 0.0 for the first (|0.3|), -0.1 for the second (0), -0.2 for the third (0.3).
  EXPECT_NEAR(k.constant, (0.3 + 0.0 + 0.3) / 3, 1e-15);
  EXPECT_TRUE(k.beats_both());
  EXPECT_NEAR(k.worst_time_share, 6.0 / 100, 1e-15);
  // A "model" that predicts the other runs' mean is the constant baseline: no skill.
  for (auto& r : runs) {
    double others = 0;
    for (const auto& q : runs) others += &q == &r ? 0.0 : q.dem.settled.i_inf;
    r.windows[0].comparison.d_index = others / 2 - r.dem.settled.i_inf;
  }
  k = pipeline::skill(runs, 0);
  EXPECT_NEAR(k.model, k.constant, 1e-15);
  EXPECT_FALSE(k.beats_both());
  // Persistence that already equals the outcome cannot be beaten.
  for (auto& r : runs) {
    r.windows[0].comparison.d_index = 0.01;
    r.windows[0].dem_index_at_window_end = r.dem.settled.i_inf;
  }
  EXPECT_FALSE(pipeline::skill(runs, 0).beats_both());
  // A window without a prediction still counts: as no pattern (I = 0), not agreeing.
  runs[0].windows[0].comparison.available = false;
  runs[0].windows[0].verdict.available = false;
  k = pipeline::skill(runs, 0);
  EXPECT_EQ(k.runs, 3u);
  EXPECT_EQ(k.failed, 1u);
  EXPECT_NEAR(k.model, (0.3 + 0.01 + 0.01) / 3, 1e-15);
  // One settled run: no constant baseline, no verdict.
  EXPECT_EQ(pipeline::skill({runs[0]}, 0).runs, 1u);
  EXPECT_TRUE(std::isnan(pipeline::skill({runs[0]}, 0).model));
}

TEST(AgreementCriteria, SkillLeavesOutRunsAWindowDoesNotApplyTo) {
  // The borrowed window applies to runs of the source's bed only: the others, and the source
  // itself, are left out of its skill (and of its constant baseline), not counted as I = 0.
  const auto s = pipeline::read_agreement_settings(pipeline::default_agreement_settings_path());
  std::vector<pipeline::RunRecord> runs = {settled_run(-0.3, 0.02, -0.05, 100, s),
                                           settled_run(-0.1, -0.02, -0.05, 120, s),
                                           settled_run(+0.1, 0.02, -0.02, 200, s)};
  runs[2].windows[0].applies = false;
  const pipeline::Skill k = pipeline::skill(runs, 0);
  EXPECT_EQ(k.runs, 2u);
  EXPECT_NEAR(k.model, 0.02, 1e-15);
  EXPECT_NEAR(k.constant, (0.2 + 0.2) / 2, 1e-15);  // each against the other alone
  EXPECT_EQ(pipeline::skill(runs, pipeline::kBorrowedWindow).runs, 0u);  // runs without the window
}

TEST(AgreementCriteria, TheWallLatticeOfOldRunFilesIsFibonacci) {
  // The key came with the ring lattice: a rough case without it is a Fibonacci-wall run, although
  // parsing it now gives the default, rings.
  dem::Case rough;
  rough.wall = dem::WallKind::rough;
  rough.wall_lattice = dem::RoughLattice::rings;
  EXPECT_EQ(pipeline::wall_lattice_of("[tumbler]\nwall = \"rough\"\n", rough), "fibonacci");
  EXPECT_EQ(pipeline::wall_lattice_of("[tumbler]\nwall = \"rough\"\nwall_lattice = \"rings\"\n", rough), "rings");
  rough.wall_lattice = dem::RoughLattice::fibonacci;
  EXPECT_EQ(pipeline::wall_lattice_of("[tumbler]\nwall_lattice = \"fibonacci\"\n", rough), "fibonacci");
  dem::Case smooth;
  smooth.wall = dem::WallKind::smooth;
  EXPECT_EQ(pipeline::wall_lattice_of("[tumbler]\nwall = \"smooth\"\n", smooth), "");
}
