// The settings of the blind DEM -> reduced prediction (docs/agreement-settings.toml,
// docs/agreement.md): drift windows (checked against the DEM's constants), the reduced model's
// discretisation, the fill it uses, DEM thresholds and the agreement tolerances. Every key is
// required; a missing key, a wrong type or a value out of range throws std::invalid_argument
// naming the file, the key, the value and the allowed range.
#pragma once

#include <string>

namespace pipeline {

struct AgreementSettings {
  std::string source;  // the file read
  double early_from_s = 2.0, early_to_s = 6.0, late_from_turns = 3.0;
  int min_count = 5;
  double se_target_m = 2e-4;
  int cells = 200;
  double rel_tol = 1e-6, abs_tol = 1e-9;
  bool achieved_fill = true;  // fill = "achieved" (else "case")
  double settled_window_s = 50.0, pattern_threshold = 0.05, t_half_smoothing_s = 2.0,
         max_time_s = 300.0;
  // Agreement of one run and window: |ΔI| <= max(di_floor, di_share |I_inf(DEM)|), the t_half
  // ratio within [1/ratio_tolerance, ratio_tolerance], and the same pattern.
  double di_floor = 0.03, di_share = 0.25, ratio_tolerance = 2.0;
  // Skill over all settled runs against the persistence and constant baselines, and the cost goal.
  double persistence_average_s = 2.0, max_time_share = 0.2;
  // The drift tables' sampling error carried into the prediction (reduced/uncertainty.hpp).
  int uncertainty_samples = 64;
  int uncertainty_seed = 1;
};

AgreementSettings read_agreement_settings(const std::string& path);
// The default file, relative to the source tree (set at build time).
std::string default_agreement_settings_path();

}  // namespace pipeline
