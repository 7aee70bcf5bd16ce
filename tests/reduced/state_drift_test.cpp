// Drift by state (reduced/state_drift.hpp): the reader of the DEM's /drift_state table, exact
// pooling, the limit in which it is the x-only model, and the steady state of a composition-
// dependent drift against its closed form (docs/reduced-model.md §13).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "closure_table.hpp"
#include "reduced/discretisation.hpp"
#include "reduced/gsl_util.hpp"
#include "reduced/prediction.hpp"
#include "reduced/state_drift.hpp"
#include "reduced/steady_state.hpp"

using namespace reduced;

namespace {

// The same rows in every one of the DEM's five bins, passes split evenly.
StateDriftTable copies_in_every_bin(const DriftTable& rows) {
  StateDriftTable t;
  t.origin = "test";
  for (int b = 0; b < 5; ++b) {
    t.states.push_back((b + 0.5) / 5.0);
    DriftTable bin = rows;
    for (auto& n : bin.n_small) n /= 5.0;
    for (auto& n : bin.n_large) n /= 5.0;
    t.bins.push_back(bin);
  }
  return t;
}

std::string csv_of(const StateDriftTable& t) {
  std::ostringstream s;
  s.precision(17);
  s << "c_large,x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s,"
       "pass_period_small_s,pass_period_large_s,n_small,n_large\n";
  for (std::size_t b = 0; b < t.bins.size(); ++b) {
    const DriftTable& r = t.bins[b];
    for (std::size_t i = 0; i < r.x_m.size(); ++i)
      s << t.states[b] << ',' << r.x_m[i] << ',' << r.mean_dx_small_m[i] << ',' << r.mean_dx_large_m[i] << ','
        << r.var_dx_small_m2[i] << ',' << r.var_dx_large_m2[i] << ','
        << 0.5 * (r.pass_period_small_s[i] + r.pass_period_large_s[i]) << ',' << r.pass_period_small_s[i] << ','
        << r.pass_period_large_s[i] << ',' << r.n_small[i] << ',' << r.n_large[i] << '\n';
  }
  return s.str();
}

const char* kHeader =
    "c_large,x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s,"
    "pass_period_small_s,pass_period_large_s,n_small,n_large\n";

}  // namespace

TEST(StateDrift, OneStateEverywhereIsTheXOnlyModel) {
  // Every bin holding the same drift: the state model must be the x-only model of the same passes.
  const Bed bed = make_bed(0.07, 0.3);
  const StateDriftTable t = copies_in_every_bin(closure_table(bed, 21, 0.98, 1000.0));
  const Transport by_state = transport_from_state_table(t);
  ASSERT_EQ(by_state.drift_states.size(), 5u);
  const Transport x_only = transport_from_passes(interpolated_passes(pooled(t)));
  const Prediction a = predict(bed, by_state, 0.5), b = predict(bed, x_only, 0.5);
  EXPECT_EQ(a.pattern, b.pattern);
  EXPECT_NEAR(a.index_final, b.index_final, 1e-9);
  EXPECT_NEAR(a.index_steady_analytic, b.index_steady_analytic, 1e-7);  // ODE quadrature vs closed form
  EXPECT_NEAR(a.t_half, b.t_half, 1e-6 * b.t_half);
}

TEST(StateDrift, PoolingIsExact) {
  // Random passes in three composition bins at two x: the pooled row is the statistics of all.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> dx(1e-4, 3e-3);
  std::uniform_real_distribution<double> period(1.0, 2.0);
  StateDriftTable t;
  t.origin = "test";
  std::vector<double> all[2][2], time[2][2];  // [x][species]
  for (int b = 0; b < 3; ++b) {
    t.states.push_back(0.1 + 0.2 * b);
    DriftTable bin;
    for (int xi = 0; xi < 2; ++xi) {
      bin.x_m.push_back(xi == 0 ? -0.01 : 0.02);
      for (int sp = 0; sp < 2; ++sp) {
        const int n = 10 + 7 * b + 3 * sp;
        double s = 0, s2 = 0, tt = 0;
        for (int k = 0; k < n; ++k) {
          const double d = dx(rng) * (1 + b), p = period(rng);
          all[xi][sp].push_back(d);
          time[xi][sp].push_back(p);
          s += d, s2 += d * d, tt += p;
        }
        const double mean = s / n, var = (s2 - s * s / n) / (n - 1);
        (sp == 0 ? bin.mean_dx_small_m : bin.mean_dx_large_m).push_back(mean);
        (sp == 0 ? bin.var_dx_small_m2 : bin.var_dx_large_m2).push_back(var);
        (sp == 0 ? bin.pass_period_small_s : bin.pass_period_large_s).push_back(tt / n);
        (sp == 0 ? bin.n_small : bin.n_large).push_back(n);
      }
    }
    t.bins.push_back(bin);
  }
  const DriftTable p = pooled(t);
  ASSERT_EQ(p.x_m.size(), 2u);
  for (int xi = 0; xi < 2; ++xi)
    for (int sp = 0; sp < 2; ++sp) {
      const auto& d = all[xi][sp];
      double s = 0, s2 = 0, tt = 0;
      for (std::size_t k = 0; k < d.size(); ++k) s += d[k], s2 += d[k] * d[k], tt += time[xi][sp][k];
      const double n = static_cast<double>(d.size()), mean = s / n, var = (s2 - s * s / n) / (n - 1);
      EXPECT_NEAR((sp == 0 ? p.mean_dx_small_m : p.mean_dx_large_m)[xi], mean, 1e-15);
      EXPECT_NEAR((sp == 0 ? p.var_dx_small_m2 : p.var_dx_large_m2)[xi], var, 1e-12 * var);
      EXPECT_NEAR((sp == 0 ? p.pass_period_small_s : p.pass_period_large_s)[xi], tt / n, 1e-13);
      EXPECT_EQ((sp == 0 ? p.n_small : p.n_large)[xi], n);
    }
}

TEST(StateDrift, SteadyStateMatchesItsClosedForm) {
  // v(x, c) = v0(x)(1 + (k − 1)c), common D: the zero-flux condition u′ = v/D with u = logit c
  // integrates to F(u) = u/k − (1 − 1/k) ln(k + e^−u) = Ψ(x) + C, Ψ = ∫₀ˣ v0/D. Two nodes, c = 0
  // and 1, carry v0 and k v0. The analytic steady state (ODE quadrature), the discrete one (second
  // order in Δx) and the transient must all land on it; ignoring the state dependence must not.
  const Bed bed = make_bed(0.07, 0.3);
  const double d = 2e-6, k = 4.0, xe = bed.x_end, v = 3.0 * d / xe;
  auto v0 = [=](double x) { return -v * std::sin(M_PI * x / xe); };
  Transport t;
  t.drift = v0;
  t.diffusivity_large = t.diffusivity_small = [=](double) { return d; };
  t.drift_states = {0.0, 1.0};
  t.drift_by_state = {v0, [=](double x) { return k * v0(x); }};
  const double phi = 0.5;
  // Closed form: Ψ(x) = v xe (cos(πx/xe) − 1)/(π d); F⁻¹ by bisection; C from the large volume.
  auto psi = [=](double x) { return v * xe * (std::cos(M_PI * x / xe) - 1.0) / (M_PI * d); };
  auto F = [=](double u) {  // ln(k + e^−u) without overflow for u ≪ 0
    const double log_term = u < 0.0 ? -u + std::log1p(k * std::exp(u)) : std::log(k + std::exp(-u));
    return u / k - (1.0 - 1.0 / k) * log_term;
  };
  auto c_of = [&](double target) {
    const double u = gsl::find_root([&](double uu) { return F(uu) - target; }, -2000.0, 2000.0, 1e-13, "F inverse");
    return 1.0 / (1.0 + std::exp(-u));
  };
  auto excess = [&](double C) {
    const double vol = gsl::integrate([&](double x) { return active_area(bed, x); }, -xe, xe, 0, 1e-12);
    return gsl::integrate([&](double x) { return active_area(bed, x) * c_of(psi(x) + C); }, -xe, xe, 0, 1e-11) / vol -
           phi;
  };
  const double C = gsl::find_root(excess, -50.0, 50.0, 1e-12, "C");
  const AnalyticSteadyState steady(bed, t, phi, 8192);
  double worst = 0.0;
  for (int i = -10; i <= 10; ++i) {
    const double x = 0.95 * xe * i / 10.0;
    worst = std::max(worst, std::fabs(steady.concentration(x) - c_of(psi(x) + C)));
  }
  EXPECT_LT(worst, 1e-8);
  // The discrete steady state converges at second order to the closed form.
  std::vector<double> err;
  for (int n : {50, 100, 200}) {
    const auto c = discrete_steady_state(bed, t, n, phi);
    const Grid g = make_grid(bed, n);
    double e = 0.0;
    for (int i = 0; i < n; ++i) e = std::max(e, std::fabs(c[i] - steady.concentration(g.centre(i))));
    err.push_back(e);
  }
  const double order = std::log2(err[1] / err[2]);
  std::printf("state-dependent steady state: max error %.3g %.3g %.3g at N = 50 100 200, order %.3f; ODE vs closed form %.2g\n",
              err[0], err[1], err[2], order, worst);
  EXPECT_GT(order, 1.8) << err[0] << " " << err[1] << " " << err[2];
  EXPECT_LT(order, 2.2);
  // The transient ends on the discrete steady state.
  const FiniteVolumeModel model(bed, t, 100, phi);
  const TransientResult tr = run_transient(model, {});
  const auto cd = discrete_steady_state(bed, t, 100, phi);
  double off = 0.0;
  for (int i = 0; i < 100; ++i) off = std::max(off, std::fabs(tr.final_state[i] - cd[i]));
  EXPECT_LT(off, 1e-4);
  // The same field without its state dependence (the drift at c = 0 everywhere) is another state.
  Transport flat = t;
  flat.drift_states.clear();
  flat.drift_by_state.clear();
  const AnalyticSteadyState other(bed, flat, phi, 8192);
  EXPECT_GT(std::fabs(other.index() - steady.index()), 0.01);
}

TEST(StateDrift, ReadsTheRunsCsvAndRefusesBadRows) {
  // A table tumbler run wrote (the R = 7 cm ring-wall run at t = 13.65 s): 33 rows in 4 bins.
  const StateDriftTable run = read_state_drift_csv(std::string(TUMBLER_SOURCE_DIR) + "/cases/reduced/paper_rings_state_t13.csv");
  ASSERT_EQ(run.states, (std::vector<double>{0.1, 0.3, 0.5, 0.7}));
  EXPECT_EQ(run.bins[0].x_m.size() + run.bins[1].x_m.size() + run.bins[2].x_m.size() + run.bins[3].x_m.size(), 33u);
  EXPECT_EQ(run.bins[0].mean_dx_small_m[0], 0.001028039896);
  EXPECT_EQ(run.bins[3].lines.back(), 34);
  // The layout round trip, then refusals.
  const Bed bed = make_bed(0.07, 0.3);
  const StateDriftTable t = copies_in_every_bin(closure_table(bed, 9, 0.9, 500.0));
  const StateDriftTable back = parse_state_drift_csv(csv_of(t), "t.csv");
  ASSERT_EQ(back.states, t.states);
  EXPECT_EQ(back.bins[2].x_m, t.bins[2].x_m);
  EXPECT_EQ(back.bins[4].mean_dx_large_m, t.bins[4].mean_dx_large_m);
  EXPECT_EQ(back.bins[1].lines.front(), 2 + 9);  // the file's own line of the bin's first row
  auto refuses = [](const std::string& text, const std::string& what) {
    try {
      parse_state_drift_csv(text, "t.csv");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string row_a = "0.3,-0.01,1e-4,2e-4,1e-5,1e-5,1.5,1.5,1.5,100,100\n";
  const std::string row_b = "0.3,0.01,1e-4,2e-4,1e-5,1e-5,1.5,1.5,1.5,100,100\n";
  refuses(std::string(kHeader) + "1.3,-0.01,1e-4,2e-4,1e-5,1e-5,1.5,1.5,1.5,100,100\n" + row_b,
          "t.csv:2: column c_large = 1.3 is out of range: a share of large particles, in [0, 1]");
  refuses(std::string(kHeader) + row_a + "0.1,0.01,1e-4,2e-4,1e-5,1e-5,1.5,1.5,1.5,100,100\n",
          "t.csv:3: c_large = 0.1 follows 0.3");
  refuses(std::string(kHeader) + row_b + row_a, "x_m = -0.01 after 0.01: x_m must increase within a bin");
  refuses(std::string(kHeader) + row_a + "0.3,0.01,1e-4,2e-4,-1e-5,1e-5,1.5,1.5,1.5,100,100\n",
          "t.csv (c_large = 0.3):3: column var_dx_small_m2 row 2 = -1e-05 is out of range");
  refuses(std::string(kHeader) + row_b, "must cover both halves of the bed");
  refuses(std::string(kHeader) + row_a + "0.3,0.01,1e-4,2e-4,1e-5,1e-5,1.5,1.5,1.5,100,1\n",
          "t.csv (c_large = 0.3):3: column n_large row 2 = 1 is out of range: a table by state needs >= 2 passes per row");
  refuses(std::string("x_m,c_large\n"), "the first column of a table by state must be c_large");
}

TEST(StateDrift, BinsMeasuredNowhereAreLeftOutAndGapsTakeTheNearestBin) {
  // Bin 0.1 has too few passes anywhere; bin 0.9 lacks x = 0.02, where bin 0.5 stands in.
  const std::string text = std::string(kHeader) +
                           "0.1,-0.02,0,1e-3,1e-5,1e-5,1.5,1.5,1.5,5,5\n"
                           "0.1,0.02,0,1e-3,1e-5,1e-5,1.5,1.5,1.5,5,5\n"
                           "0.5,-0.02,0,3e-3,1e-5,1e-5,1.5,1.5,1.5,100,100\n"
                           "0.5,0.02,0,-3e-3,1e-5,1e-5,1.5,1.5,1.5,100,100\n"
                           "0.9,-0.02,0,6e-3,1e-5,1e-5,1.5,1.5,1.5,100,100\n";
  const StateDriftTable t = parse_state_drift_csv(text, "t.csv");
  EXPECT_EQ(measured_rows(t), (std::vector<int>{0, 2, 1}));
  const Transport tr = transport_from_state_table(t);
  ASSERT_EQ(tr.drift_states, (std::vector<double>{0.5, 0.9}));
  EXPECT_NEAR(drift_at(tr, -0.02, 0.9), 6e-3 / 1.5, 1e-15);
  EXPECT_NEAR(drift_at(tr, 0.02, 0.9), -3e-3 / 1.5, 1e-15);  // bin 0.5's, nearest measured at x
  EXPECT_NEAR(drift_at(tr, -0.02, 0.7), 4.5e-3 / 1.5, 1e-15);  // linear in c between nodes
  EXPECT_NEAR(drift_at(tr, -0.02, 0.2), 3e-3 / 1.5, 1e-15);    // held below the first node
  StateModelSettings strict;
  strict.min_passes = 1000;
  EXPECT_THROW(transport_from_state_table(t, strict), std::invalid_argument);
}

RC_GTEST_PROP(StateDrift, SwappingSpeciesNegatesTheIndex, ()) {
  // c → 1 − c with v(x, c) → −v(x, 1 − c) and D_L ↔ D_S: the same dynamics seen from the other species.
  const Bed bed = make_bed(0.07, 0.3);
  const double d = 2e-6, xe = bed.x_end;
  const double a = *rc::gen::inRange(-300, 301) / 100.0, g = *rc::gen::inRange(-90, 91) / 100.0;
  const double c1 = *rc::gen::inRange(10, 45) / 100.0, c2 = *rc::gen::inRange(55, 90) / 100.0;
  Transport t;
  t.drift = [=](double x) { return a * d / xe * std::sin(M_PI * x / xe); };
  t.diffusivity_large = [=](double) { return d; };
  t.diffusivity_small = [=](double) { return 1.3 * d; };
  t.drift_states = {c1, c2};
  t.drift_by_state = {t.drift, [=, f = t.drift](double x) { return (1.0 + g) * f(x) + 0.5 * d / xe; }};
  const double phi = 0.4;
  const AnalyticSteadyState s(bed, t, phi, 2048), w(bed, species_swapped(t), 1.0 - phi, 2048);
  RC_ASSERT(std::fabs(s.index() + w.index()) < 1e-9);
}

TEST(StateDrift, BorrowedDeparturesAreTheSourcesOwn) {
  // Another scene's x-only drift plus this table's departures: at every row and node,
  // v(x, c_b) − v_base(x) is the bin's measured drift minus the table's pooled drift.
  const std::string text = std::string(kHeader) +
                           "0.3,-0.02,1e-4,3e-3,1e-5,1e-5,1.5,1.4,1.6,100,100\n"
                           "0.3,0.02,2e-4,-3e-3,1e-5,1e-5,1.5,1.4,1.6,100,100\n"
                           "0.7,-0.02,-1e-4,1e-3,1e-5,1e-5,1.5,1.5,1.5,300,100\n"
                           "0.7,0.02,0,-2e-3,1e-5,1e-5,1.5,1.5,1.5,100,50\n";
  const StateDriftTable t = parse_state_drift_csv(text, "t.csv");
  const DriftTable p = pooled(t);
  Transport base;
  base.drift = [](double x) { return 1e-4 * x; };
  base.diffusivity_large = base.diffusivity_small = [](double) { return 1e-6; };
  const Transport borrowed = with_state_departures(base, t);
  ASSERT_EQ(borrowed.drift_states, t.states);
  for (std::size_t b = 0; b < 2; ++b)
    for (std::size_t i = 0; i < 2; ++i) {
      const DriftTable& r = t.bins[b];
      const double bin = r.mean_dx_large_m[i] / r.pass_period_large_s[i] - r.mean_dx_small_m[i] / r.pass_period_small_s[i];
      const double all = p.mean_dx_large_m[i] / p.pass_period_large_s[i] - p.mean_dx_small_m[i] / p.pass_period_small_s[i];
      EXPECT_NEAR(drift_at(borrowed, r.x_m[i], t.states[b]) - base.drift(r.x_m[i]), bin - all, 1e-15);
    }
  EXPECT_EQ(borrowed.diffusivity_large(0.01), 1e-6);
  EXPECT_THROW(with_state_departures(borrowed, t), std::invalid_argument);  // already by state
}

TEST(StateDrift, InterpolationHoldsTheEndsAndANanShare) {
  const std::vector<double> nodes = {0.2, 0.6};
  auto value = [](std::size_t b) { return b == 0 ? 1.0 : 3.0; };
  double slope = -1;
  EXPECT_NEAR(interpolate_in_state(nodes, 0.4, value, &slope), 2.0, 1e-15);
  EXPECT_NEAR(slope, 5.0, 1e-14);
  EXPECT_EQ(interpolate_in_state(nodes, 0.1, value, &slope), 1.0);
  EXPECT_EQ(slope, 0.0);
  EXPECT_EQ(interpolate_in_state(nodes, 0.9, value, &slope), 3.0);
  EXPECT_EQ(slope, 0.0);
  // A NaN share (a solver's trial state) must not read past the nodes: node 0 is held.
  const StateWeights w = state_weights(nodes, std::nan(""));
  EXPECT_EQ(w.lo, 0u);
  EXPECT_EQ(w.upper, 0.0);
}
