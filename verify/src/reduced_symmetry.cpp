// Case "symmetry": the laws that hold for all inputs, on one closure-driven run each
// (tests/reduced holds the RapidCheck versions over random inputs): species swap I → −I,
// mirror-symmetric input → mirror-symmetric solution, v, D → s v, s D keeps the steady state and
// divides t_half by s, −I_max(f, 1 − φ) <= I(t) <= I_max(f, φ).
#include <algorithm>
#include <cmath>

#include "reduced/closure.hpp"
#include "reduced/steady_state.hpp"
#include "verify/reduced_cases.hpp"

namespace verify {

using namespace reduced;

void reduced_symmetry_case(Report& r, const ReducedOptions& o) {
  const std::string group = "reduced: symmetries (closure f=0.3, φ=0.4, N=100)";
  const Bed bed = make_bed(0.07, 0.3);
  const double phi = 0.4, s = 7.0;
  const int n = 100;
  const Transport base = closure_transport(bed, ClosureParameters{});
  const CaseRun run = run_to_steady(bed, base, phi, n, o.fault, true);
  const CaseRun swapped = run_to_steady(bed, species_swapped(base), 1.0 - phi, n, o.fault, true);
  const CaseRun fast = run_to_steady(bed, scaled(base, s), phi, n, o.fault, true);
  add_run_checks(r, group, "closure run", run);

  const AnalyticSteadyState exact(bed, base, phi, 8192);
  r.add(group, "I_inf vs analytic steady-state I", run.transient.index_final, exact.index(), 2e-4,
        "steady_state.hpp (common D); tol: N=100 discretisation error");

  double swap_err = 0.0;
  const auto& a = run.transient.index;
  const auto& b = swapped.transient.index;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    swap_err = std::max(swap_err, std::fabs(a[k] + b[k]));
  r.add(group, "swap labels: max_t |I(t) + I_swapped(t)|", swap_err, 0.0, 1e-6,
        "c → 1 − c, v → −v, D_L ↔ D_S, φ → 1 − φ maps the PDE onto itself");

  double mirror = 0.0;
  const auto& c = run.transient.final_state;
  for (int i = 0; i < n; ++i) mirror = std::max(mirror, std::fabs(c[i] - c[n - 1 - i]));
  r.add(group, "mirror: max|c_i − c_{N−1−i}| at t_end", mirror, 0.0, 1e-8,
        "odd v, even D and A: x → −x symmetry");

  double steady = 0.0;
  for (int i = 0; i < n; ++i)
    steady = std::max(steady, std::fabs(c[i] - fast.transient.final_state[i]));
  r.add(group, "scale v, D by 7: max|Δc_steady|", steady, 0.0, kSteadyTol,
        "v/D unchanged: same zero-flux state");
  r.add(group, "scale v, D by 7: 7·t_half(7)/t_half(1)", s * fast.transient.t_half,
        run.transient.t_half, 1e-5, "time rescaling t → t/s", true);

  const double upper = perfect_segregation_index(bed, phi);
  const double lower = -perfect_segregation_index(bed, 1.0 - phi);
  r.add_property(group, "−I_max(f,1−φ) <= I(t) <= I_max(f,φ) at all samples (3 runs)",
                 run.transient.index_min >= lower && run.transient.index_max <= upper &&
                     fast.transient.index_min >= lower && fast.transient.index_max <= upper &&
                     -swapped.transient.index_max >= lower && -swapped.transient.index_min <= upper,
                 "rearrangement: perfect bands maximise |I|");
}

}  // namespace verify
