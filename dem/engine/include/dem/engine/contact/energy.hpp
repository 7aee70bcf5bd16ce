// The energy terms of one contact over one step (docs/contact-model.md; docs/verification.md checks the ledger): what the
// dashpot and the tangential force take from the bodies, what the springs store, and what a
// moving wall puts in. Every force loop calls these, so the ledger adds the same numbers whichever
// loop ran a contact.
#pragma once

#include "dem/engine/vec3.hpp"

namespace dem {

// Energy the normal dashpot dissipates: 2 γ_n m_eff v_n² Δt.
inline double dashpot_loss(double gamma, double m_eff, double vn, double dt) {
  return 2.0 * gamma * m_eff * vn * vn * dt;
}

// What the tangential force takes from the bodies (−F_t·V_t Δt) minus what its spring stores
// (Δ ½ k_s |ζ|²): positive while it slides, O(Δt²) while it sticks.
inline double friction_loss(const Vec3& ft, const Vec3& vel, double vn, const Vec3& n, double ks,
                            const Vec3& zeta, const Vec3& old_zeta, double dt) {
  return -dot(ft, vel - vn * n) * dt - 0.5 * ks * (norm2(zeta) - norm2(old_zeta));
}

// Energy held in a tangential spring, ½ k_s |ζ|² (lost when the contact opens).
inline double spring_energy(double ks, const Vec3& zeta) { return 0.5 * ks * norm2(zeta); }

// Elastic energy of a contact: ½ k_n δ² + ½ (k_s/k_n) k_n |ζ|².
inline double contact_elastic_energy(double kn, double ks_ratio, double overlap, const Vec3& zeta) {
  return 0.5 * kn * overlap * overlap + 0.5 * ks_ratio * kn * norm2(zeta);
}

// Work a moving wall does on a particle: F·v_wall Δt, F the force on the particle.
inline double wall_work(const Vec3& force_on_particle, const Vec3& wall_v, double dt) {
  return dot(force_on_particle, wall_v) * dt;
}

}  // namespace dem
