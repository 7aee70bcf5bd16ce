// Error in restitution and contact time against Δt_c/Δt for a binary head-on collision of
// 2 mm spheres, worst case and mean over the phase of contact onset within a step.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "verify/collision.hpp"
#include "verify/contact_cases.hpp"

namespace verify {

std::vector<ConvergenceRow> convergence_study(double e, int phases, const dem::Faults& faults) {
  std::vector<ConvergenceRow> rows;
  for (double ratio : {5.0, 10.0, 20.0, 50.0, 100.0, 200.0}) {
    ConvergenceRow row{ratio, 0, 0, 0, 0, 0};
    for (int k = 0; k < phases; ++k) {
      CollisionSetup s;
      s.contact.restitution = e;
      s.faults = faults;
      s.dt_ratio = ratio;
      s.onset_phase = (k + 0.5) / phases;
      const auto r = collide(s);
      const double de = (r.restitution - e) / e;
      const double dtc = (r.contact_time - s.contact.collision_time) / s.contact.collision_time;
      row.e_worst = std::max(row.e_worst, std::fabs(de));
      row.tc_worst = std::max(row.tc_worst, std::fabs(dtc));
      row.e_mean += de / phases;
      row.tc_mean += dtc / phases;
      row.steps_per_contact = static_cast<long>(std::ceil(ratio));
    }
    rows.push_back(row);
  }
  return rows;
}

void print_convergence(std::ostream& out, const std::vector<ConvergenceRow>& rows, double e) {
  char line[256];
  std::snprintf(line, sizeof line,
                "binary head-on collision, 2 mm + 2 mm, e = %.3g; relative errors over onset phases\n"
                "%8s %8s %12s %12s %12s %12s %8s %8s\n",
                e, "tc/dt", "steps", "e worst", "e mean", "tc worst", "tc mean", "order e", "order tc");
  out << line;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    double oe = NAN, ot = NAN;
    if (k > 0) {
      const double h = std::log(rows[k - 1].dt_ratio / r.dt_ratio);
      oe = std::log(r.e_worst / rows[k - 1].e_worst) / h;
      ot = std::log(r.tc_worst / rows[k - 1].tc_worst) / h;
    }
    std::snprintf(line, sizeof line, "%8.0f %8ld %12.3e %12.3e %12.3e %12.3e %8.2f %8.2f\n",
                  r.dt_ratio, r.steps_per_contact, r.e_worst, r.e_mean, r.tc_worst, r.tc_mean, oe, ot);
    out << line;
  }
}

}  // namespace verify
