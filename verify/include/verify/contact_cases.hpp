// `tumbler verify contact`: the DEM contact core against analytic references.
// Each group lives in its own file under verify/src/contact/.
#pragma once

#include <iosfwd>
#include <vector>

#include "dem/engine/contact/law.hpp"
#include "verify/report.hpp"

namespace verify {

struct ContactOptions {
  dem::Faults faults;  // injected physics faults (empty in normal runs)
  int phases = 32;     // contact-onset phases averaged over within a step
};

Report run_contact_cases(const ContactOptions& o);

void binary_collision_cases(Report& r, const ContactOptions& o);
void wall_impact_cases(Report& r, const ContactOptions& o);
void oblique_impact_cases(Report& r, const ContactOptions& o);
void energy_cases(Report& r, const ContactOptions& o);
void statics_cases(Report& r, const ContactOptions& o);
void hard_cases(Report& r, const ContactOptions& o);

// Error in e and contact time against Δt_c/Δt, worst case and mean over onset phases.
struct ConvergenceRow {
  double dt_ratio;
  double e_worst, e_mean, tc_worst, tc_mean;  // relative errors
  long steps_per_contact;
};
std::vector<ConvergenceRow> convergence_study(double restitution, int phases,
                                              const dem::Faults& faults = {});
// An elastic frictionless gas in a closed sphere: relative energy error over a run.
struct GasResult {
  double dt_ratio, max_error, final_error;
  long rebuilds;
};
GasResult elastic_gas(int n, double dt_ratio, long steps, const dem::Faults& faults = {});

void print_convergence(std::ostream& out, const std::vector<ConvergenceRow>& rows,
                       double restitution);

}  // namespace verify
