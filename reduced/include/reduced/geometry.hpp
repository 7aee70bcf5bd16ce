// Bed geometry of a sphere of radius R filled to volume fraction f with a flat free surface
// (docs/reduced-model.md §1). x is the rotation (polar) axis, x = 0 the equator. In every slice
// x = const the bed is the part of the disc of radius ρ(x) = √(R² − x²) below the chord at signed
// height h(f) (h < 0 below the centre for f < 1/2).
#pragma once

namespace reduced {

struct Bed {
  double radius = 0.0;          // R [m]
  double fill = 0.0;            // f, volume fraction of the sphere occupied by the bed
  double surface_height = 0.0;  // h [m], signed height of the free surface above the centre
  double x_end = 0.0;           // active axial extent |x| < √(R² − h²) [m]
  double x_bed = 0.0;           // axial extent of all solids (R for f >= 1/2) [m]
};

// Validates R > 0 and f in (0, 1); solves (1 + η)²(2 − η)/4 = f for η = h/R.
Bed make_bed(double radius_m, double fill);

double slice_radius(const Bed& bed, double x);        // ρ(x)
double surface_half_chord(const Bed& bed, double x);  // L(x) = √(ρ² − h²), 0 where no surface
double bed_area(const Bed& bed, double x);            // A(x; f): all solids in the slice
// Solids that never reach the free surface in solid-body rotation: the disc r < h of each slice
// and, where ρ(x) <= h, the whole slice (polar caps). Zero for f <= 1/2.
double inert_area(const Bed& bed, double x);
double active_area(const Bed& bed, double x);         // bed_area − inert_area

double bed_volume(const Bed& bed);     // f · 4πR³/3 (closed form)
double active_volume(const Bed& bed);  // ∫ active_area dx (quadrature)

// Pass period of solid-body rotation at rate ω [rad/s]: T = 2 A_act / (ω L²) (material crosses
// the free-surface half-chord at rate ωL²/2 per unit length).
double rotation_pass_period(const Bed& bed, double x, double omega);

// I_max(f, φ): paper eq. (1) for perfect LSL segregation of a large share φ of the bed volume
// (large particles at |x| > x*, small ones inside). SLS perfect segregation gives −I_max(f, 1 − φ).
double perfect_segregation_index(const Bed& bed, double large_fraction);

}  // namespace reduced
