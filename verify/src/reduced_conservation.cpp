// Case "conservation": the large volume is conserved to 1e-10 relative and c stays in [0, 1] on the
// same runs, fronts up to Péclet 10³ (cell Péclet vΔx/D up to 10), smooth and discontinuous v.
#include <cmath>
#include <cstdio>

#include "verify/reduced_cases.hpp"

namespace verify {

using namespace reduced;

void reduced_conservation_case(Report& r, const ReducedOptions& o) {
  const std::string group = "reduced: conservation and boundedness";
  const double D = 1e-6;
  for (double fill : {0.3, 0.5}) {
    const Bed bed = make_bed(0.07, fill);
    for (double pe : {10.0, 100.0, 1000.0}) {
      const Transport t = sine_drift(bed.x_end, pe * D / bed.x_end, D);
      char label[96];
      std::snprintf(label, sizeof label, "f=%.1f Pe=%g N=200 sine v", fill, pe);
      add_run_checks(r, group, label, run_to_steady(bed, t, 0.5, 200, o.fault));
    }
  }
  // A discontinuous drift: |v| jumps by 4x at |x| = 0.4123 x_end (inside a cell). v is odd with
  // v(0) = 0: at Pe = 1000 the halves exchange large particles only through c ~ e^(−Pe) at the
  // equator, so an asymmetric v(0) would freeze a split that the unique steady state undoes only
  // after an exponentially long time (docs §7).
  const Bed bed = make_bed(0.07, 0.4);
  const double v0 = 1000.0 * D / bed.x_end, xj = 0.4123 * bed.x_end;
  const Transport t = constant_diffusion(
      [=](double x) { return ((x > 0) - (x < 0)) * (std::fabs(x) < xj ? 0.25 * v0 : v0); }, D);
  add_run_checks(r, group, "f=0.4 Pe=1000 N=200 discontinuous v",
                 run_to_steady(bed, t, 0.4, 200, o.fault));
}

}  // namespace verify
