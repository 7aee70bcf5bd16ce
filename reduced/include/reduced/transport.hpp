// Transport fields of the axial model (docs/reduced-model.md §2): the relative drift v = u_L − u_S
// and the per-species diffusivities, all SI, as functions of the axial position x on the active
// extent. Built from per-pass drift statistics (u = μ/T, D = σ²/(2T)) or given directly.
#pragma once

#include <functional>
#include <vector>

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
  // Drift that depends on the local large share c as well (docs/reduced-model.md §13):
  // v(x, c) = v_b(x) at the nodes c_b (increasing), linear in c between them and held beyond.
  // Empty: v(x) = drift(x) for every c. When set, `drift` is only the reference for time scales.
  std::vector<double> drift_states;
  std::vector<std::function<double(double)>> drift_by_state;
  bool depends_on_state() const { return !drift_states.empty(); }
};

// Weights of the nodes c_b at c: hat functions, held beyond the first and last node; at most two
// non-zero, at indices `lo` and `lo + 1`, with slope d(weight of lo + 1)/dc (0 where held).
struct StateWeights {
  std::size_t lo = 0;
  double upper = 0.0;  // weight of node lo + 1 (that of lo is 1 − upper)
  double slope = 0.0;  // d upper / dc
};
StateWeights state_weights(const std::vector<double>& states, double c);

// The one interpolation in c of values given per node (value(b) for node b), and its slope
// d/dc (may be null): every user of drift by state goes through it.
template <class Value>
double interpolate_in_state(const std::vector<double>& states, double c, Value value, double* slope = nullptr) {
  if (slope) *slope = 0.0;
  if (states.size() == 1) return value(std::size_t{0});
  const StateWeights w = state_weights(states, c);
  const double lo = value(w.lo), hi = value(w.lo + 1);
  if (slope) *slope = w.slope * (hi - lo);
  return (1.0 - w.upper) * lo + w.upper * hi;
}

// v(x, c): drift(x) without states, else the interpolation above (t passed validate_states).
double drift_at(const Transport& t, double x, double c);

// u_s = μ_s/T_s, D_s = σ_s²/(2T_s); kramers_moyal = true.
Transport transport_from_passes(DriftSource source);

// v, D_L, D_S multiplied by s (> 0): same steady state, time scale divided by s.
Transport scaled(const Transport& t, double s);

// Species exchanged (c → 1 − c): v → −v, D_L ↔ D_S.
Transport species_swapped(const Transport& t);

// The drift entering the flux: v, plus the Kramers–Moyal term when the fields ask for it. The
// diffusivities do not depend on c, so neither does that term: with states, each node's drift
// gets the same term (`effective_drift_by_state`, one value per node).
double effective_drift(const Bed& bed, const Transport& t, double x);
double kramers_moyal_drift(const Bed& bed, const Transport& t, double x);
std::vector<double> effective_drift_by_state(const Bed& bed, const Transport& t, double x);

// Checks that states are increasing in [0, 1], one function per node; names the offending node.
void validate_states(const Transport& t);

}  // namespace reduced
