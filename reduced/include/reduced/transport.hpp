// Transport fields of the axial model (docs/reduced-model.md §2): the relative drift v = u_L − u_S
// and the per-species diffusivities, all SI, as functions of the axial position x on the active
// extent. Built from per-pass drift statistics (u = μ/T, D = σ²/(2T)) or given directly.
#pragma once

#include <functional>

#include "reduced/geometry.hpp"

namespace reduced {

// Per-pass statistics of particles entering the flowing layer at x (drift table or closure).
struct PassStatistics {
  double mean_small = 0.0, mean_large = 0.0;      // μ_s: mean axial displacement per pass [m]
  double var_small = 0.0, var_large = 0.0;        // σ_s²: its variance [m²]
  double period_small = 0.0, period_large = 0.0;  // T_s: time between entries [s]
};
using DriftSource = std::function<PassStatistics(double x)>;

struct Transport {
  std::function<double(double)> drift;              // v(x) = u_L − u_S [m/s]
  std::function<double(double)> diffusivity_large;  // D_L(x) [m²/s]
  std::function<double(double)> diffusivity_small;  // D_S(x) [m²/s]
  // Per-pass jumps measured at the entry position give the Kramers–Moyal (Itô) form
  // J_s = A c_s u_s − ∂x(D_s A c_s); after the common return current this adds
  // −(1/A) ∂x[A (D_L − D_S)] to v (docs §2.3). Off for fields given directly in Fickian form.
  bool kramers_moyal = false;
};

// u_s = μ_s/T_s, D_s = σ_s²/(2T_s); kramers_moyal = true.
Transport transport_from_passes(DriftSource source);

// v, D_L, D_S multiplied by s (> 0): same steady state, time scale divided by s.
Transport scaled(const Transport& t, double s);

// Species exchanged (c → 1 − c): v → −v, D_L ↔ D_S.
Transport species_swapped(const Transport& t);

// The drift entering the flux: v, plus the Kramers–Moyal term when the fields ask for it.
double effective_drift(const Bed& bed, const Transport& t, double x);

}  // namespace reduced
