// The contact law's arithmetic for one contact, branch-free, on plain numbers (the force loops
// run it in SIMD lanes). ContactLaw::evaluate (contact/law.hpp) is the same kernel on vectors.
#pragma once

#include <algorithm>
#include <cmath>

#include "dem/engine/contact/faults.hpp"
#include "dem/engine/contact/parameters.hpp"

namespace dem {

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
  explicit KernelConstants(const ContactParameters& p, double w0sq_, double gamma_, const Faults& f = {})
      : w0sq(w0sq_), gamma(gamma_), stiffness_ratio(p.stiffness_ratio), clamp(p.clamp_attraction),
        rotate(!f.history_not_rotated), coulomb(!f.no_coulomb_cap) {}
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

}  // namespace dem
