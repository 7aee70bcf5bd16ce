// Cases "steady-order" (discrete steady state → analytic steady state, order measured, for the
// three forms of D) and "manufactured" (a manufactured steady solution with a source gives the
// scheme's order in space with D depending on c).
#include <cmath>
#include <cstdio>
#include <numbers>

#include "reduced/gsl_util.hpp"
#include "reduced/steady_state.hpp"
#include "verify/reduced_cases.hpp"

namespace verify {

using namespace reduced;

namespace {

const std::vector<int> kCells = {25, 50, 100, 200, 400};

void order_rows(Report& r, const std::string& group, const std::string& label,
                const std::vector<double>& errors, double expected, double slack,
                const std::string& source) {
  const double p = observed_order(kCells, errors);
  char q[128];
  std::snprintf(q, sizeof q, "%s: observed order (N=25..400)", label.c_str());
  r.add(group, q, p, expected, slack, source);
  std::string series = label + " errors:";
  for (size_t i = 0; i < kCells.size(); ++i) {
    char b[48];
    std::snprintf(b, sizeof b, " N=%d %.3e", kCells[i], errors[i]);
    series += b;
  }
  r.note(series);
}

}  // namespace

void reduced_steady_order_case(Report& r, const ReducedOptions& o) {
  const std::string group = "reduced: transient → discrete → analytic steady state";
  const Bed bed = make_bed(0.07, 0.4);
  const double D = 1e-6, v0 = 10.0 * D / bed.x_end, xe = bed.x_end;
  struct Form {
    const char* name;
    Transport t;
  };
  Transport common = sine_drift(xe, v0, D);
  Transport proportional = common;
  proportional.diffusivity_large = [=](double) { return 2.0 * D; };
  Transport general = common;
  general.diffusivity_large = [=](double x) { return D * (1.0 + 0.5 * x * x / (xe * xe)); };
  for (const Form& form : {Form{"common D", common}, Form{"D_L = 2 D_S", proportional},
                           Form{"D_L = D_S(1 + x²/2x_e²)", general}}) {
    const AnalyticSteadyState exact(bed, form.t, 0.5, 8192);
    std::vector<double> profile_err, index_err;
    CaseRun finest;
    for (int n : kCells) {
      CaseRun run = run_to_steady(bed, form.t, 0.5, n, o.fault);
      const auto ref = exact.on_grid(run.grid);
      double e = 0.0;
      for (int i = 0; i < n; ++i) e = std::max(e, std::fabs(run.transient.final_state[i] - ref[i]));
      profile_err.push_back(e);
      index_err.push_back(std::fabs(run.transient.index_final - exact.index()));
      finest = std::move(run);
    }
    const std::string label = std::string(form.name) + " (" + to_string(exact.form()) + ")";
    add_run_checks(r, group, label + " N=400", finest);
    r.add(group, label + ": I_inf N=400 vs analytic I", finest.transient.index_final,
          exact.index(), 1e-4, "steady_state.hpp closed form, fine-grid quadrature");
    order_rows(r, group, label + " max|c − c_exact|", profile_err, 2.0, 0.25,
               "midpoint rule in logit c_{i+1} − logit c_i = vΔx/D: 2nd order");
    order_rows(r, group, label + " |I − I_exact|", index_err, 2.0, 0.25,
               "2nd-order profile and volume constraint");
  }
}

void reduced_manufactured_case(Report& r, const ReducedOptions& o) {
  const std::string group = "reduced: manufactured steady solution";
  const Bed bed = make_bed(0.07, 0.35);
  const double xe = bed.x_end, D = 1e-6, v0 = 5.0 * D / xe, pi = std::numbers::pi;
  // c*(x) = 0.5 + 0.3 sin(1.3πξ + 0.4), ξ = x/x_end; v = v0(0.5 + ξ); D_L = D(1 + 0.3ξ), D_S = 0.6D.
  auto exact = [=](double x) { return 0.5 + 0.3 * std::sin(1.3 * pi * x / xe + 0.4); };
  auto slope = [=](double x) { return 0.3 * 1.3 * pi / xe * std::cos(1.3 * pi * x / xe + 0.4); };
  Transport t;
  t.drift = [=](double x) { return v0 * (0.5 + x / xe); };
  t.diffusivity_large = [=](double x) { return D * (1.0 + 0.3 * x / xe); };
  t.diffusivity_small = [=](double) { return 0.6 * D; };
  auto flux = [&](double x) {  // J* = A[c*(1 − c*)v − D(c*) c*′]
    const double c = exact(x);
    const double d = (1.0 - c) * t.diffusivity_large(x) + c * t.diffusivity_small(x);
    return active_area(bed, x) * (c * (1.0 - c) * t.drift(x) - d * slope(x));
  };
  const double phi =
      gsl::integrate([&](double x) { return active_area(bed, x) * exact(x); }, -xe, xe) /
      active_volume(bed);
  std::vector<double> max_err, l1_err, point_err;
  for (int n : kCells) {
    FiniteVolumeModel model(bed, t, n, phi, o.fault);
    const Grid& g = model.grid();
    const auto& w = model.true_cell_volumes();
    std::vector<double> source(n), mean(n);
    for (int i = 0; i < n; ++i) {
      source[i] = (flux(g.face(i + 1)) - flux(g.face(i))) / w[i];  // ∫_cell ∂J*/∂x / W_i, exact
      mean[i] = gsl::integrate([&](double x) { return active_area(bed, x) * exact(x); },
                               g.face(i), g.face(i + 1), 0.0, 1e-13) / w[i];
    }
    model.set_source(source);
    TransientOptions opt;
    opt.rel_tol = kVerifyRelTol;
    opt.abs_tol = kVerifyAbsTol;
    opt.find_half_time = false;
    opt.keep_profiles = false;
    opt.throw_on_failure = false;
    const TransientResult tr = run_transient(model, opt);
    if (!tr.failure.empty())
      r.add_property(group, "N=" + std::to_string(n) + ": integration completed (" + tr.failure + ")",
                     false, "CVODE BDF reached the end of the run");
    double em = 0.0, e1 = 0.0, wt = 0.0, ep = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = std::fabs(tr.final_state[i] - mean[i]);
      em = std::max(em, e);
      ep = std::max(ep, std::fabs(tr.final_state[i] - exact(g.centre(i))));
      e1 += w[i] * e;
      wt += w[i];
    }
    max_err.push_back(em);
    point_err.push_back(ep);
    l1_err.push_back(e1 / wt);
    if (n == kCells.back()) {
      r.add(group, "N=400: large volume, max rel. change", tr.max_volume_error, 0.0,
            kConservationTol, "Σ W_i s_i = 0: the source is a flux difference");
      r.add(group, "N=400: Jacobian vs central differences",
            jacobian_mismatch(model, tr.final_state), 0.0, kJacobianTol,
            "independent finite-difference Jacobian");
      r.add_property(group, "N=400: steady state reached", tr.steady, "max Δc between samples < 0.1·rtol");
    }
  }
  order_rows(r, group, "A-weighted L1 error vs cell means of c*", l1_err, 2.0, 0.25,
             "SG flux, central D(c̄): 2nd order");
  order_rows(r, group, "max error vs c*(x_i) at cell centres", point_err, 2.0, 0.25,
             "the flux reads c_i as the value at the centre: 2nd order");
  // Against A-weighted cell means the end cells are first order: there A'/A ~ 1/(x_end − x), so
  // mean and centre value differ by O(Δx) (docs §9). Reported, not a pass/fail row.
  std::string series = "max error vs A-weighted cell means of c* (first order at the ends):";
  for (size_t i = 0; i < kCells.size(); ++i) {
    char b[48];
    std::snprintf(b, sizeof b, " N=%d %.3e", kCells[i], max_err[i]);
    series += b;
  }
  r.note(series);
}

}  // namespace verify
