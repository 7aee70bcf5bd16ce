// The contact law of d'Ortona, Thomas & Lueptow (2016), Sec. II B, as a pure function.
//
// Normal: F_n = [k_n δ − 2 γ_n m_eff (V·n)] n with k_n = m_eff [(π/Δt_c)² + γ_n²] and
// γ_n = −ln e / Δt_c, so every pair has the same collision time Δt_c and restitution e.
// Tangential (default): Cundall & Strack spring F_t = −k_s ζ, |F_t| ≤ μ F_n⁺ enforced by
// rescaling ζ; ζ accumulates the contact-point tangential velocity and is rotated into the
// current tangent plane each step, keeping its length (docs/contact-model.md).
#pragma once

#include "dem/engine/contact/faults.hpp"
#include "dem/engine/contact/kernel.hpp"
#include "dem/engine/contact/parameters.hpp"
#include "dem/engine/vec3.hpp"

namespace dem {

// The law with its derived constants: k_n = m_eff ω0², damping force 2 γ_n m_eff v_n.
class ContactLaw {
 public:
  // `faults` is the verification hook (contact/faults.hpp); production code never passes it.
  explicit ContactLaw(const ContactParameters& p, const Faults& faults = {});

  const ContactParameters& parameters() const { return p_; }
  const Faults& faults() const { return faults_; }
  double gamma() const { return gamma_; }          // γ_n [1/s], as used (sign fault included)
  double omega0_squared() const { return w0sq_; }  // (π/Δt_c)² + γ_n² [1/s²]
  double normal_stiffness(double m_eff) const { return m_eff * w0sq_; }
  double tangential_stiffness(double m_eff) const { return p_.stiffness_ratio * m_eff * w0sq_; }
  // Largest stable step of velocity Verlet for one contact, normal or tangential (tangential
  // frequency √(7/2 · k_s/k_n) ω0 for solid spheres); a run with a larger Δt is refused.
  double stable_time_step() const;

  struct Input {
    Vec3 normal;        // unit normal, from j (or the wall) towards i
    double overlap;     // δ > 0
    Vec3 velocity;      // V = velocity of i's contact point minus j's (or the wall's)
    double m_eff;       // reduced mass; m_i for a wall or a fixed particle
    double friction;    // μ for this pair
  };
  struct Output {
    Vec3 force;             // total force on i (on j it is −force)
    Vec3 tangential_force;  // its tangential part (gives the torques)
    double normal_force;    // signed F_n along the normal (< 0: attractive)
    Vec3 history;           // ζ to keep for the next step
  };
  // Evaluates the law for one contact over a step dt, given the history ζ of the previous step.
  Output evaluate(const Input& in, const Vec3& history, double dt) const;

 private:
  ContactParameters p_;
  Faults faults_;
  double gamma_;
  double w0sq_;
};

inline ContactLaw::Output ContactLaw::evaluate(const Input& in, const Vec3& history, double dt) const {
  const double hx = history.x, hy = history.y, hz = history.z;
  const Vec3& n = in.normal;
  const Vec3& u = in.velocity;
  const KernelConstants k(p_, w0sq_, gamma_, faults_);
  const ContactKernelOut o =
      p_.tangential == TangentialModel::cundall_strack
          ? contact_kernel<TangentialModel::cundall_strack>(k, n.x, n.y, n.z, in.overlap, u.x, u.y, u.z, in.m_eff, in.friction, hx, hy, hz, dt)
          : contact_kernel<TangentialModel::literal_sign>(k, n.x, n.y, n.z, in.overlap, u.x, u.y, u.z, in.m_eff, in.friction, hx, hy, hz, dt);
  return {{o.fx, o.fy, o.fz}, {o.tfx, o.tfy, o.tfz}, o.fn, {o.hx, o.hy, o.hz}};
}

}  // namespace dem
