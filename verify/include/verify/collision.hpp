// One isolated collision run through the full DEM engine (dem::Simulation): two free spheres
// head-on or oblique, or one sphere against a flat or spherical wall. Gravity is off; the
// approach is timed so that contact starts at a chosen phase within a step.
#pragma once

#include "dem/engine/contact/law.hpp"

namespace verify {

enum class Target { particle, flat_wall, sphere_wall };

struct CollisionSetup {
  double d1 = 2e-3, d2 = 2e-3;   // diameters [m] (d2 unused for walls)
  Target target = Target::particle;
  double density = 1308.0;
  double speed = 1.0;            // relative approach speed [m/s]
  double angle_deg = 0.0;        // impact angle from the normal
  double mu = 0.7;               // friction of this contact
  double spin = 0.0;             // initial spin of particle 1 about the axis normal to the
                                 // plane of impact [rad/s]
  double onset_phase = 0.0;      // in [0, 1): contact begins this fraction into a step
  double dt_ratio = 50.0;        // Δt_c / Δt
  double wall_speed = 0.0;       // tangential surface speed of the wall [m/s] (sphere: ω R)
  double sphere_radius = 0.035;  // for Target::sphere_wall
  dem::ContactParameters contact;
  dem::Faults faults;            // verification hook: injected physics faults (none by default)
};

struct CollisionResult {
  double restitution = 0.0;            // −(V_after·n)/(V_before·n), normal relative velocity
  double contact_time = 0.0;           // δ > 0, from the exact onset to the interpolated end [s]
  double force_time = 0.0;             // F_n > 0 (unclamped value), interpolated end [s]
  double tangential_restitution = 0.0; // −u_after/u_before, contact-point tangential velocity
  double spin_after = 0.0;             // particle 1, about the axis normal to the impact plane
  double spin_change = 0.0;
  double tangential_velocity_change = 0.0;  // Δv_t of particle 1's centre along the impact plane
  double normal_impulse_plus = 0.0;    // ∫ F_n⁺ dt [N s]
  double normal_impulse = 0.0;         // ∫ F_n dt [N s]
  double dashpot_work = 0.0;           // ∫ −2γ m_eff v_n² dt [J]
  double tangential_work = 0.0;        // ∫ F_t · V_t dt [J]
  double max_overlap = 0.0;            // [m]
  double max_history_off_plane = 0.0;  // max |F_t·n| / |F_t| over the contact
  double max_coulomb_excess = 0.0;     // max (|F_t| − μ F_n⁺) [N]
  long sliding_steps = 0;              // steps with |F_t| at the Coulomb limit μ F_n⁺
  double kinetic_before = 0.0, kinetic_after = 0.0;
  double normal_kinetic_before = 0.0;  // ½ m_eff V_n²
  double m1 = 0.0, m_eff = 0.0, r1 = 0.0;
  double u_mid = 0.0;                  // contact-point tangential velocity at half the contact
  double u_before = 0.0;
  long steps = 0;
};

CollisionResult collide(const CollisionSetup& setup);

// The restitution the clamped law F_n ≥ 0 produces (Schwager & Pöschel 2007): the contact ends
// where kδ + 2γ m δ' = 0, before δ returns to zero. Returns {e_eff, contact duration}.
struct Clamped {
  double restitution, duration;
};
Clamped clamped_reference(double restitution, double collision_time);

}  // namespace verify

namespace verify {
// Gross sliding moves the contact-point tangential velocity by μ ∫F_n⁺ dt / m, except during the
// short initial stick while the spring loads: k_s u0 t < μ (2γ m v0 + k_n v0 t), i.e. for
// t < t_s = 2γμ / (ω0² (k_s/k_n · tan ψ − μ)). The missing impulse is ½ μ 2γ m v0 t_s, a share
// γ t_s / (1 + e) of the total. Returns twice that, plus one step, as a relative tolerance.
double sliding_impulse_tolerance(const dem::ContactParameters& c, double mu, double tan_psi,
                                 double dt);
}  // namespace verify
