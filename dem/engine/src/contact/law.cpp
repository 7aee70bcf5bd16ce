#include "dem/engine/contact/law.hpp"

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

ContactLaw::ContactLaw(const ContactParameters& p, const Faults& faults) : p_(p), faults_(faults) {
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
  if (faults_.gamma_wrong_sign) gamma_ = -gamma_;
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

}  // namespace dem
