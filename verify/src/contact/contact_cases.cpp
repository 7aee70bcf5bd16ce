#include "verify/contact_cases.hpp"

namespace verify {

Report run_contact_cases(const ContactOptions& o) {
  Report r;
  binary_collision_cases(r, o);
  wall_impact_cases(r, o);
  oblique_impact_cases(r, o);
  energy_cases(r, o);
  statics_cases(r, o);
  hard_cases(r, o);
  return r;
}

}  // namespace verify
