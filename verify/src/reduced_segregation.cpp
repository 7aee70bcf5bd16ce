// Case "segregation": the bed geometry against closed forms and strong-drift runs against the
// perfect-segregation index I_max(f, φ) (paper eq. 1; ≈ 0.41 at f = 1/2).
#include <cmath>
#include <numbers>

#include "reduced/gsl_util.hpp"
#include "reduced/steady_state.hpp"
#include "verify/reduced_cases.hpp"

namespace verify {

using namespace reduced;

void reduced_segregation_case(Report& r, const ReducedOptions& o) {
  const std::string group = "reduced: geometry and perfect segregation";
  const double pi = std::numbers::pi, R = 0.07;
  for (double fill : {0.1, 0.3, 0.5, 0.7}) {
    const Bed bed = make_bed(R, fill);
    const double v = 2.0 * gsl::integrate([&](double x) { return bed_area(bed, x); }, 0.0, bed.x_bed);
    r.add(group, "∫A dx / (4πR³/3), f=" + std::to_string(fill).substr(0, 3), v / (4 * pi * R * R * R / 3),
          fill, 1e-10, "cap volume π(R+h)²(2R−h)/3", true);
  }
  {  // f = 1/2, φ = 1/2: A = π(R² − x²)/2, boundary ξ³ − 3ξ + 1 = 0, ξ = 2cos(4π/9).
    const Bed bed = make_bed(R, 0.5);
    const double xi = 2.0 * std::cos(4.0 * pi / 9.0);
    const double large = 0.75 * (1 - xi * xi) * (1 - xi * xi);  // ⟨|x|⟩/R of the polar bands
    const double small = 3.0 * (xi * xi / 2 - xi * xi * xi * xi / 4);
    r.add(group, "I_max(1/2, 1/2)", perfect_segregation_index(bed, 0.5), large - small, 1e-10,
          "closed form, hemisphere", false);
    r.add(group, "pass period ω T(0) at f = 1/2", rotation_pass_period(bed, 0.0, 1.0), pi, 1e-12,
          "two passes per turn: T = 2A/(ωL²) = π/ω", true);
  }
  {  // f = 0.7: inert core π h² and caps; active + inert = A.
    const Bed bed = make_bed(R, 0.7);
    const double h = bed.surface_height;
    r.add(group, "f=0.7 inert area at x=0 / πh²", inert_area(bed, 0.0) / (pi * h * h), 1.0, 1e-14,
          "disc r < h never meets the chord", true);
    r.add(group, "f=0.7 active area at x_end", active_area(bed, bed.x_end), 0.0, 1e-12,
          "slice radius = h: the chord shrinks to a point");
  }
  // Strong drift: I_inf close to ±I_max and bounded by it at all times.
  struct Run {
    double fill, phi, sign;
    const char* label;
  };
  const double D = 1e-6;
  for (const Run& c : {Run{0.5, 0.5, 1.0, "LSL f=0.5 φ=0.5"}, Run{0.3, 0.3, -1.0, "SLS f=0.3 φ=0.3"}}) {
    const Bed bed = make_bed(R, c.fill);
    const Transport t = sine_drift(bed.x_end, c.sign * 300.0 * D / bed.x_end, D);
    const CaseRun run = run_to_steady(bed, t, c.phi, 400, o.fault);
    add_run_checks(r, group, std::string(c.label) + " Pe=300 N=400", run);
    const double upper = perfect_segregation_index(bed, c.phi);
    const double lower = -perfect_segregation_index(bed, 1.0 - c.phi);
    const AnalyticSteadyState exact(bed, t, c.phi, 8192);
    r.add(group, std::string(c.label) + ": I_inf vs analytic I", run.transient.index_final,
          exact.index(), 1e-4, "steady_state.hpp; tol: N=400 discretisation error");
    r.add_property(group, std::string(c.label) + ": −I_max(f,1−φ) <= I(t) <= I_max(f,φ)",
                   run.transient.index_min >= lower && run.transient.index_max <= upper,
                   "rearrangement bound");
    r.add_property(group, std::string(c.label) + ": |I_inf| > 0.9 I_max of its sign",
                   c.sign * run.transient.index_final > 0.9 * (c.sign > 0 ? upper : -lower),
                   "front width ~ x_e/Pe");
  }
}

}  // namespace verify
