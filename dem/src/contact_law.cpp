#include "dem/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dem {

void inject_fault(Faults& f, const std::string& name) {
  if (name == "gamma-sign") f.gamma_wrong_sign = true;
  else if (name == "mass-not-reduced") f.mass_not_reduced = true;
  else if (name == "history-not-rotated") f.history_not_rotated = true;
  else if (name == "no-coulomb-cap") f.no_coulomb_cap = true;
  else if (name == "wall-velocity-ignored") f.wall_velocity_ignored = true;
  else
    throw std::invalid_argument("unknown fault '" + name +
                                "' (allowed: gamma-sign, mass-not-reduced, history-not-rotated, "
                                "no-coulomb-cap, wall-velocity-ignored)");
}

ContactLaw::ContactLaw(const ContactParameters& p) : p_(p) {
  if (!(p.collision_time > 0.0) || !std::isfinite(p.collision_time))
    throw std::invalid_argument("collision_time = " + std::to_string(p.collision_time) +
                                " s: must be > 0");
  if (!(p.restitution > 0.0 && p.restitution <= 1.0))
    throw std::invalid_argument("restitution = " + std::to_string(p.restitution) +
                                ": must be in (0, 1]");
  if (!(p.stiffness_ratio >= 0.0) || !std::isfinite(p.stiffness_ratio))
    throw std::invalid_argument("stiffness_ratio = " + std::to_string(p.stiffness_ratio) +
                                ": must be >= 0");
  gamma_ = -std::log(p.restitution) / p.collision_time;
  if (p.faults.gamma_wrong_sign) gamma_ = -gamma_;
  const double w = std::numbers::pi / p.collision_time;
  w0sq_ = w * w + gamma_ * gamma_;
}

double ContactLaw::stable_time_step() const {
  // Velocity Verlet on x'' + 2γx' + ω²x = 0 with the force at half-step velocities is stable
  // for ω Δt < 2(√(1 + ζ²) − ζ), ζ = γ/ω; the tangential spring has ω_t = √(7 k_s/(2 k_n)) ω0.
  const double w0 = std::sqrt(w0sq_);
  const double w = w0 * std::max(1.0, std::sqrt(3.5 * p_.stiffness_ratio));
  const double z = std::fabs(gamma_) / w;
  return 2.0 / w * (std::sqrt(1.0 + z * z) - z);
}

ContactLaw::Output ContactLaw::evaluate(const Input& in, const Vec3& history, double dt) const {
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
