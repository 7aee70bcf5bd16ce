// The contact law of d'Ortona, Thomas & Lueptow (2016), Sec. II B, as a pure function.
//
// Normal: F_n = [k_n δ − 2 γ_n m_eff (V·n)] n with k_n = m_eff [(π/Δt_c)² + γ_n²] and
// γ_n = −ln e / Δt_c, so every pair has the same collision time Δt_c and restitution e.
// Tangential (default): Cundall & Strack spring F_t = −k_s ζ, |F_t| ≤ μ F_n⁺ enforced by
// rescaling ζ; ζ accumulates the contact-point tangential velocity and is rotated into the
// current tangent plane each step, keeping its length (docs/contact-model.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/vec3.hpp"

namespace dem {

enum class TangentialModel {
  cundall_strack,  // vector spring, capped by rescaling the history (default)
  literal_sign,    // the paper's printed form: F_t = −min(μ F_n⁺, k_s|ζ|) V̂_s
};

// Deliberate physics faults, used only by the verification suite to show that every case can
// fail. Never set in production runs.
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

// User-facing material parameters; everything else is derived from them.
struct ContactParameters {
  double collision_time = 1e-4;       // Δt_c [s]
  double restitution = 0.87;          // e, in (0, 1]
  double stiffness_ratio = 2.0 / 7.0; // k_s / k_n
  bool clamp_attraction = false;      // F_n ≥ 0 (Schwager & Pöschel 2007) instead of the pure law
  TangentialModel tangential = TangentialModel::cundall_strack;
  Faults faults;
};

// The law with its derived constants: k_n = m_eff ω0², damping force 2 γ_n m_eff v_n.
class ContactLaw {
 public:
  explicit ContactLaw(const ContactParameters& p);

  const ContactParameters& parameters() const { return p_; }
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
  double gamma_;
  double w0sq_;
};

// Inline: it is the innermost call of the force loop (docs/performance.md).
inline ContactLaw::Output ContactLaw::evaluate(const Input& in, const Vec3& history, double dt) const {
  const Vec3& n = in.normal;
  const double vn = dot(in.velocity, n);
  double fn = in.m_eff * (w0sq_ * in.overlap - 2.0 * gamma_ * vn);
  if (p_.clamp_attraction) fn = std::max(fn, 0.0);
  const double fn_plus = std::max(fn, 0.0);

  // Keep ζ in the current tangent plane with its length unchanged (the pair has rotated).
  Vec3 zeta = history;
  if (!p_.faults.history_not_rotated) {
    const double len2 = norm2(zeta);
    zeta -= dot(zeta, n) * n;
    const double plane2 = norm2(zeta);
    if (plane2 > 0.0) zeta *= std::sqrt(len2 / plane2);
  }
  const Vec3 vt = in.velocity - vn * n;
  zeta += vt * dt;

  const double ks = p_.stiffness_ratio * in.m_eff * w0sq_;
  const double cap = in.friction * fn_plus;
  Vec3 ft;
  if (p_.tangential == TangentialModel::cundall_strack) {
    ft = -ks * zeta;
    const double ft_len = norm(ft);
    if (ft_len > cap && !p_.faults.no_coulomb_cap) {
      // Sliding: the spring is stretched only as far as Coulomb allows.
      zeta = ks > 0.0 ? zeta * (cap / ft_len) : Vec3{};
      ft = -ks * zeta;
    }
  } else {
    // Literal form: magnitude min(μ F_n⁺, k_s|ζ|), direction opposite to the current sliding
    // velocity; ζ = ∫ V_s dt is not rescaled.
    const double vt_len = norm(vt);
    double mag = ks * norm(zeta);
    if (!p_.faults.no_coulomb_cap) mag = std::min(mag, cap);
    ft = vt_len > 0.0 ? vt * (-mag / vt_len) : Vec3{};
  }
  return {fn * n + ft, ft, fn, zeta};
}

}  // namespace dem
