// The transient from the well-mixed bed c = φ to the steady state (docs/reduced-model.md §7):
// CVODE BDF on the finite-volume system, sampled on a logarithmic time grid, stopped once the
// state no longer moves (max |Δc| between samples below a threshold), with the half-time found by CVODE's
// root finder on a second pass.
#pragma once

#include <string>
#include <vector>

#include "reduced/cvode_integrator.hpp"
#include "reduced/discretisation.hpp"

namespace reduced {

struct SolverSettings {
  int cells = 200;
  double rel_tol = 1e-6;
  double abs_tol = 1e-9;
};

struct TransientOptions {
  double rel_tol = 1e-6, abs_tol = 1e-9;
  int samples_per_decade = 20;
  double first_sample = 1e-4;   // first sample at this fraction of model.time_scale()
  double max_time = 1e4;        // give up after this many time scales
  double steady_threshold = 0;  // max|Δc| between samples to call it steady; 0 → 0.1 · rel_tol
  bool find_half_time = true;
  bool keep_profiles = true;
  // If not empty: sample exactly at these times (increasing) and stop after the last one.
  std::vector<double> sample_times;
  // false: a CVODE failure ends the run early and is reported in `failure` instead of thrown.
  bool throw_on_failure = true;
};

struct TransientResult {
  std::vector<double> times, index;     // I(t) at the samples (t = 0 first)
  std::vector<std::vector<double>> profiles;  // c at the samples (if kept)
  std::vector<double> final_state;
  double initial_volume = 0.0;
  double max_volume_error = 0.0;        // max_t |V_L(t) − V_L(0)| / V_L(0), true geometry
  double c_min = 1.0, c_max = 0.0;      // over all samples and cells
  double index_min = 0.0, index_max = 0.0;
  double t_end = 0.0;
  bool steady = false;                  // stopping criterion met before max_time
  double index_final = 0.0;             // I_inf
  double t_half = 0.0;                  // first time I reaches I_inf/2 (NaN if I_inf = 0)
  SolverStats stats;                    // main pass
  SolverStats half_time_stats;          // root-finding pass
  std::string failure;                  // CVODE's message if the run ended early (else empty)
};

TransientResult run_transient(const FiniteVolumeModel& model, const TransientOptions& options);

}  // namespace reduced
