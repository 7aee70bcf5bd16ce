// Helpers shared by the reduced-model verification cases: the run-to-steady driver, the checks
// every run gets, the test fields and the order fit.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "verify/reduced_cases.hpp"

namespace verify {

using namespace reduced;

std::vector<std::string> reduced_case_names() {
  return {"conservation", "steady-order", "manufactured", "symmetry", "hard-cases", "segregation"};
}

Report run_reduced_case(const std::string& name, const ReducedOptions& o) {
  Report r;
  if (name != "all") {
    const auto names = reduced_case_names();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string all = "all";
      for (const auto& n : names) all += ", " + n;
      throw std::invalid_argument("case = '" + name + "' is unknown: allowed " + all);
    }
  }
  auto want = [&](const char* n) { return name == "all" || name == n; };
  // A solver failure (CVODE giving up, a root not bracketed) is a failed case, not a crash.
  auto guarded = [&](const char* n, void (*run)(Report&, const ReducedOptions&)) {
    if (!want(n)) return;
    try {
      run(r, o);
    } catch (const std::exception& e) {
      r.add_property(std::string("reduced: ") + n, std::string("completed: ") + e.what(), false,
                     "the case must run to the end");
    }
  };
  guarded("conservation", &reduced_conservation_case);
  guarded("steady-order", &reduced_steady_order_case);
  guarded("manufactured", &reduced_manufactured_case);
  guarded("symmetry", &reduced_symmetry_case);
  guarded("hard-cases", &reduced_hard_cases);
  guarded("segregation", &reduced_segregation_case);
  if (o.fault != Fault::none) r.note("injected fault: " + fault_name(o.fault));
  return r;
}

CaseRun run_to_steady(const Bed& bed, const Transport& t, double phi, int cells, Fault fault,
                      bool find_half_time) {
  const FiniteVolumeModel model(bed, t, cells, phi, fault);
  TransientOptions opt;
  opt.rel_tol = kVerifyRelTol;
  opt.abs_tol = kVerifyAbsTol;
  opt.find_half_time = find_half_time;
  opt.keep_profiles = false;
  opt.throw_on_failure = false;  // a solver failure is a failed row, and the other rows still run
  CaseRun run;
  run.transient = run_transient(model, opt);
  run.discrete_steady = discrete_steady_state(bed, t, cells, phi);
  run.grid = model.grid();
  run.jacobian_mismatch = jacobian_mismatch(model, run.transient.final_state);
  return run;
}

void add_run_checks(Report& r, const std::string& group, const std::string& label,
                    const CaseRun& run) {
  const auto& tr = run.transient;
  r.add_property(group, label + ": integration completed" +
                            (tr.failure.empty() ? std::string() : " (" + tr.failure + ")"),
                 tr.failure.empty(), "CVODE BDF reached the end of the run");
  r.add(group, label + ": large volume, max rel. change", tr.max_volume_error, 0.0,
        kConservationTol, "conservation of ∫A c dx (flux form, J = 0 at the ends)");
  // The semi-discrete scheme is invariant on [0, 1] exactly (tests/reduced/scheme_test.cpp); the
  // integrated solution may leave it by no more than the integrator's absolute tolerance.
  r.add(group, label + ": min(0, min c) over samples", std::min(0.0, tr.c_min), 0.0,
        kVerifyAbsTol, "SG flux: dc/dt >= 0 at c = 0; tol atol");
  r.add(group, label + ": max(0, max c − 1) over samples", std::max(0.0, tr.c_max - 1.0), 0.0,
        kVerifyAbsTol, "SG flux: dc/dt <= 0 at c = 1; tol atol");
  double diff = 0.0;
  for (size_t i = 0; i < tr.final_state.size(); ++i)
    diff = std::max(diff, std::fabs(tr.final_state[i] - run.discrete_steady[i]));
  r.add(group, label + ": max|c(t_end) − c_discrete_steady|", diff, 0.0, kSteadyTol,
        "zero-flux recurrence logit c_{i+1} − logit c_i = vΔx/D, tol 100·rtol");
  r.add(group, label + ": Jacobian vs central differences", run.jacobian_mismatch, 0.0,
        kJacobianTol, "independent finite-difference Jacobian at the final state");
  r.add_property(group, label + ": steady state reached", tr.steady,
                 "max Δc between samples < 0.1·rtol, before 1e4 time scales");
}

Transport sine_drift(double x_end, double velocity, double diffusivity, int waves) {
  Transport t;
  t.drift = [=](double x) { return velocity * std::sin(waves * std::numbers::pi * x / x_end); };
  t.diffusivity_large = t.diffusivity_small = [=](double) { return diffusivity; };
  return t;
}

Transport constant_diffusion(std::function<double(double)> v, double diffusivity) {
  Transport t;
  t.drift = std::move(v);
  t.diffusivity_large = t.diffusivity_small = [=](double) { return diffusivity; };
  return t;
}

double observed_order(const std::vector<int>& cells, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    const double x = std::log(static_cast<double>(cells[i])), y = -std::log(errors[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace verify
