// The contact law's user-facing parameters (d'Ortona, Thomas & Lueptow 2016, Sec. II B): the
// collision time and restitution every pair shares, the tangential spring's stiffness ratio and
// model (docs/contact-model.md).
#pragma once

namespace dem {

enum class TangentialModel {
  cundall_strack,  // vector spring, capped by rescaling the history (default)
  literal_sign,    // the paper's printed form: F_t = −min(μ F_n⁺, k_s|ζ|) V̂_s
};

// User-facing material parameters; everything else is derived from them.
struct ContactParameters {
  double collision_time = 1e-4;       // Δt_c [s]
  double restitution = 0.87;          // e, in (0, 1]
  double stiffness_ratio = 2.0 / 7.0; // k_s / k_n
  bool clamp_attraction = false;      // F_n ≥ 0 (Schwager & Pöschel 2007) instead of the pure law
  TangentialModel tangential = TangentialModel::cundall_strack;
};

}  // namespace dem
