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

// The law on plain numbers, for one tangential model: inline and free of branches (every choice
// is a select; the options are the same for all contacts), so that the force loop can run it over
// several contacts at once in SIMD lanes (docs/performance.md). The selects give exactly the
// values of the branches they replace. h is the previous step's ζ.
struct ContactKernelOut {
  double fx, fy, fz;     // total force on i
  double tfx, tfy, tfz;  // its tangential part
  double fn;             // signed normal force
  double hx, hy, hz;     // ζ to keep for the next step
};
// The law's constants as plain numbers (a struct copy of ContactParameters inside a SIMD loop
// keeps GCC from vectorizing it).
struct KernelConstants {
  double w0sq, gamma, stiffness_ratio;
  bool clamp, rotate, coulomb;  // clamp F_n >= 0; rotate ζ into the tangent plane; cap |F_t|
  bool plain() const { return !clamp && rotate && coulomb; }
  explicit KernelConstants(const ContactParameters& p, double w0sq_, double gamma_)
      : w0sq(w0sq_), gamma(gamma_), stiffness_ratio(p.stiffness_ratio), clamp(p.clamp_attraction),
        rotate(!p.faults.history_not_rotated), coulomb(!p.faults.no_coulomb_cap) {}
};
// Plain: the production options (no clamp, no fault) as constants, which lets GCC vectorize the
// selects (it does not vectorize a select on a run-time flag); other options run the same code
// with the flags read at run time.
template <TangentialModel Model, bool Plain = false>
inline ContactKernelOut contact_kernel(const KernelConstants& k, double nx, double ny, double nz,
                                       double overlap, double ux, double uy, double uz,
                                       double m_eff, double friction, double hx, double hy,
                                       double hz, double dt) {
  const double w0sq = k.w0sq, gamma = k.gamma;
  const bool clamp = Plain ? false : k.clamp, rotate = Plain ? true : k.rotate,
             coulomb = Plain ? true : k.coulomb;
  const double vn = ux * nx + uy * ny + uz * nz;
  double fn = m_eff * (w0sq * overlap - 2.0 * gamma * vn);
  fn = clamp ? std::max(fn, 0.0) : fn;
  const double fn_plus = std::max(fn, 0.0);

  // Keep ζ in the current tangent plane with its length unchanged (the pair has rotated).
  const double len2 = hx * hx + hy * hy + hz * hz;
  const double hn = hx * nx + hy * ny + hz * nz;
  const double px = hx - nx * hn, py = hy - ny * hn, pz = hz - nz * hn;
  const double plane2 = px * px + py * py + pz * pz;
  const double keep_length = plane2 > 0.0 ? std::sqrt(len2 / plane2) : 1.0;
  // ζ += V_t Δt, V_t = V − (V·n) n.
  const double vtx = ux - nx * vn, vty = uy - ny * vn, vtz = uz - nz * vn;
  double zx = (rotate ? px * keep_length : hx) + vtx * dt;
  double zy = (rotate ? py * keep_length : hy) + vty * dt;
  double zz = (rotate ? pz * keep_length : hz) + vtz * dt;

  const double ks = k.stiffness_ratio * m_eff * w0sq;
  const double cap = friction * fn_plus;
  double tx, ty, tz;
  if constexpr (Model == TangentialModel::cundall_strack) {
    tx = zx * -ks; ty = zy * -ks; tz = zz * -ks;
    const double ft_len = std::sqrt(tx * tx + ty * ty + tz * tz);
    // Sliding: the spring is stretched only as far as Coulomb allows.
    const bool slide = ft_len > cap && coulomb;
    const double shrink = cap / ft_len;
    const double sx = ks > 0.0 ? zx * shrink : 0.0, sy = ks > 0.0 ? zy * shrink : 0.0,
                 sz = ks > 0.0 ? zz * shrink : 0.0;
    zx = slide ? sx : zx; zy = slide ? sy : zy; zz = slide ? sz : zz;
    tx = slide ? sx * -ks : tx; ty = slide ? sy * -ks : ty; tz = slide ? sz * -ks : tz;
  } else {
    // Literal form: magnitude min(μ F_n⁺, k_s|ζ|), direction opposite to the current sliding
    // velocity; ζ = ∫ V_s dt is not rescaled.
    const double vt_len = std::sqrt(vtx * vtx + vty * vty + vtz * vtz);
    const double spring = ks * std::sqrt(zx * zx + zy * zy + zz * zz);
    const double mag = coulomb ? std::min(spring, cap) : spring;
    const double scale = -mag / vt_len;
    tx = vt_len > 0.0 ? vtx * scale : 0.0;
    ty = vt_len > 0.0 ? vty * scale : 0.0;
    tz = vt_len > 0.0 ? vtz * scale : 0.0;
  }
  return {nx * fn + tx, ny * fn + ty, nz * fn + tz, tx, ty, tz, fn, zx, zy, zz};
}

inline ContactLaw::Output ContactLaw::evaluate(const Input& in, const Vec3& history, double dt) const {
  const double hx = history.x, hy = history.y, hz = history.z;
  const Vec3& n = in.normal;
  const Vec3& u = in.velocity;
  const KernelConstants k(p_, w0sq_, gamma_);
  const ContactKernelOut o =
      p_.tangential == TangentialModel::cundall_strack
          ? contact_kernel<TangentialModel::cundall_strack>(k, n.x, n.y, n.z, in.overlap, u.x, u.y, u.z, in.m_eff, in.friction, hx, hy, hz, dt)
          : contact_kernel<TangentialModel::literal_sign>(k, n.x, n.y, n.z, in.overlap, u.x, u.y, u.z, in.m_eff, in.friction, hx, hy, hz, dt);
  return {{o.fx, o.fy, o.fz}, {o.tfx, o.tfy, o.tfz}, o.fn, {o.hx, o.hy, o.hz}};
}

}  // namespace dem
