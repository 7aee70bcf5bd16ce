// One prediction of the reduced model: bed + transport → transient, analytic steady state,
// I_inf, t_half and the pattern (docs/reduced-model.md §8).
#pragma once

#include <string>

#include "reduced/discretisation.hpp"
#include "reduced/pattern.hpp"
#include "reduced/steady_state.hpp"
#include "reduced/transient.hpp"

namespace reduced {

// Defaults justified by the speed-against-error table (docs/reduced-model.md §10).
struct PredictionSettings {
  int cells = 200;
  double rel_tol = 1e-6;
  double abs_tol = 1e-9;
  int steady_intervals = 2048;  // fine grid of the analytic steady state
  bool keep_profiles = true;
  Fault fault = Fault::none;
};

struct Prediction {
  Pattern pattern = Pattern::none;
  int bands = 0;
  double index_final = 0.0;            // I_inf
  double index_steady_analytic = 0.0;  // I of the analytic steady state
  double index_max = 0.0;              // I_max(f, φ): perfect LSL
  double index_min = 0.0;              // −I_max(f, 1 − φ): perfect SLS
  double t_half = 0.0;
  DiffusionForm form = DiffusionForm::common;
  TransientResult transient;
  std::vector<double> x_centres;
  std::vector<double> steady_analytic_on_cells;
  double wall_seconds = 0.0;
  std::string steady_analytic_failure;  // why the analytic steady state is unavailable (else empty)
};

Prediction predict(const Bed& bed, const Transport& transport, double large_fraction,
                   const PredictionSettings& settings = {});

}  // namespace reduced
