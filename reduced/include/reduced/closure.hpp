// Analytic drift–curvature closure (docs/reduced-model.md §3; design.md §3; paper §III C).
// A particle entering the flowing layer at x follows X(p) = x + a(x) sin(πp) + d_s(x) p for
// p ∈ [0, 1] along the layer. Large particles ride the surface and leave at p = 1; small ones
// percolate and leave at p_S < 1. Hence μ_L = d_L and μ_S = a sin(π p_S) + d_S p_S: curvature a
// carries small particles poleward (SLS), surface drift d_L > d_S carries large ones poleward (LSL).
#pragma once

#include "reduced/geometry.hpp"
#include "reduced/transport.hpp"

namespace reduced {

struct ClosureParameters {
  double omega = 1.5707963267948966;  // rotation rate [rad/s] (15 rpm, paper)
  // Amplitudes of a(x), d_L(x), d_S(x), all = amplitude · x L(x) / x_end: odd about the equator
  // (a symmetry plane), zero there (paper: "curvature negligible at the equator") and at the pole
  // where the surface chord L vanishes; largest amplitude/2 · x_end at x = x_end/√2.
  double curvature = 0.10;       // a(x) amplitude [-]
  double surface_drift = 0.02;   // d_L(x) amplitude [-] (> 0 poleward)
  double deep_drift = -0.02;     // d_S(x) amplitude [-] (return current: < 0 equatorward)
  double small_exit = 0.5;       // p_S, where small particles leave the layer, in (0, 1]
  double sigma_small = 3e-3;     // rms per-pass axial displacement of small particles [m]
  double sigma_large = 3e-3;     // same for large particles [m]
};

// Validates the parameters (errors name the key, value and range).
void validate(const ClosureParameters& p);

// Per-pass statistics of the closure; both species pass at the solid-body rate
// T(x) = 2 A_act/(ω L²).
PassStatistics closure_passes(const Bed& bed, const ClosureParameters& p, double x);

Transport closure_transport(const Bed& bed, const ClosureParameters& p);

}  // namespace reduced
