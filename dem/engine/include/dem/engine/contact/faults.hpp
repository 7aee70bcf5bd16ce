// Deliberate physics faults: a verification-only hook (verify/, `tumbler verify contact
// --inject-fault NAME`) that shows every verification case can fail. A fault is given to
// ContactLaw's constructor and nowhere else: production code builds its law from
// ContactParameters alone, and checkpoints never store a fault.
#pragma once

#include <string>

namespace dem {

struct Faults {
  bool gamma_wrong_sign = false;       // damping with the paper's misprinted sign (γ_n < 0)
  bool mass_not_reduced = false;       // m_i in place of m_eff in k_n and the dashpot
  bool history_not_rotated = false;    // ζ left out of the new tangent plane
  bool no_coulomb_cap = false;         // tangential spring never limited by μ F_n⁺
  bool wall_velocity_ignored = false;  // walls treated as fixed even when they rotate
  bool any() const {
    return gamma_wrong_sign || mass_not_reduced || history_not_rotated || no_coulomb_cap ||
           wall_velocity_ignored;
  }
};
// Parses a fault name (gamma-sign, mass-not-reduced, history-not-rotated, no-coulomb-cap,
// wall-velocity-ignored) into `faults`; throws std::invalid_argument naming the allowed names.
void inject_fault(Faults& faults, const std::string& name);

}  // namespace dem
