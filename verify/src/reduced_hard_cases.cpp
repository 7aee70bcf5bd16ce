// Case "hard-cases": vanishing diffusion, a discontinuous v, v changing sign several times (more
// than three bands), fills of 10 % and 70 % (inert core and caps), a large share of 0.3.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "reduced/pattern.hpp"
#include "reduced/steady_state.hpp"
#include "verify/reduced_cases.hpp"

namespace verify {

using namespace reduced;

void reduced_hard_cases(Report& r, const ReducedOptions& o) {
  const std::string group = "reduced: hard cases";
  const double D = 1e-6;
  {  // Vanishing diffusion: Pe = 1e5 (cell Péclet 1000): the D → 0 limit is perfect LSL.
    const Bed bed = make_bed(0.07, 0.5);
    const CaseRun run =
        run_to_steady(bed, sine_drift(bed.x_end, 1e5 * D / bed.x_end, D), 0.5, 200, o.fault);
    add_run_checks(r, group, "Pe=1e5 N=200", run);
    // One partly filled cell per side: |ΔI| <= (2/R)·A(x*)Δx²(1/V_L + 1/V_S)·... <= 1e-3 here.
    r.add(group, "Pe=1e5: I_inf vs I_max(1/2, 1/2) (D → 0 limit)", run.transient.index_final,
          perfect_segregation_index(bed, 0.5), 1e-3, "perfect segregation, one transition cell");
  }
  {  // Discontinuous v: the face values sample v at points, so the logit increment across the
     // jump is off by at most |Δv|Δx/(2D); the volume constraint shifts C by no more, hence
     // |Δc| <= (1/4)·2·|Δv|Δx/(2D) = |Δv|Δx/(4D) (+ O(Δx²)). First order, with a constant that
     // depends on where the jump falls in its cell.
    const Bed bed = make_bed(0.07, 0.4);
    const double v0 = 20.0 * D / bed.x_end, xj = 0.4123 * bed.x_end;
    const Transport t = constant_diffusion(
        [=](double x) { return ((x > 0) - (x < 0)) * (std::fabs(x) < xj ? 0.25 * v0 : v0); }, D);
    const AnalyticSteadyState exact(bed, t, 0.4, 8192);
    std::string series = "discontinuous v: max|c − c_exact| (bound |Δv|Δx/4D):";
    CaseRun last;
    for (int n : {100, 200, 400, 800}) {
      last = run_to_steady(bed, t, 0.4, n, o.fault);
      const auto ref = exact.on_grid(last.grid);
      double e = 0.0;
      for (int i = 0; i < n; ++i) e = std::max(e, std::fabs(last.transient.final_state[i] - ref[i]));
      const double bound = 0.75 * v0 * last.grid.dx / (4.0 * D);
      char q[96], b[64];
      std::snprintf(q, sizeof q, "discontinuous v N=%d: max|c − c_exact| <= |Δv|Δx/4D", n);
      r.add(group, q, e, 0.0, bound, "midpoint rule across a jump, derived bound");
      std::snprintf(b, sizeof b, " N=%d %.3e (%.3e)", n, e, bound);
      series += b;
    }
    r.note(series);
    add_run_checks(r, group, "discontinuous v N=800", last);
  }
  {  // v = v0 sin(3πx/x_e) changes sign five times: bands L S L S L S L.
    const Bed bed = make_bed(0.07, 0.5);
    const Transport t = sine_drift(bed.x_end, 60.0 * D / bed.x_end, D, 3);
    const CaseRun run = run_to_steady(bed, t, 0.5, 200, o.fault);
    add_run_checks(r, group, "multi-band N=200", run);
    const AnalyticSteadyState exact(bed, t, 0.5, 8192);
    const int bands = count_bands(run.transient.final_state, 0.5);
    r.add(group, "multi-band: bands in the final profile", bands,
          count_bands(exact.on_grid(run.grid), 0.5), 0.0, "bands of the analytic steady state");
    r.add_property(group, "multi-band: pattern classified multi-band",
                   classify(run.transient.index_final, bands) == Pattern::multi_band,
                   "pattern.hpp: more than three bands");
    r.add(group, "multi-band: I_inf vs analytic I", run.transient.index_final, exact.index(), 2e-4,
          "steady_state.hpp; tol: N=200 discretisation error");
  }
  struct Fill {
    double fill, phi;
    const char* label;
  };
  for (const Fill& f : {Fill{0.1, 0.5, "f=0.1"}, Fill{0.7, 0.5, "f=0.7 (inert core, caps)"},
                        Fill{0.5, 0.3, "φ=0.3"}}) {
    const Bed bed = make_bed(0.07, f.fill);
    const Transport t = sine_drift(bed.x_end, -20.0 * D / bed.x_end, D);
    const CaseRun run = run_to_steady(bed, t, f.phi, 200, o.fault);
    add_run_checks(r, group, std::string(f.label) + " N=200", run);
    const AnalyticSteadyState exact(bed, t, f.phi, 8192);
    r.add(group, std::string(f.label) + ": I_inf vs analytic I", run.transient.index_final,
          exact.index(), 2e-4, "steady_state.hpp; tol: N=200 discretisation error");
  }
}

}  // namespace verify
