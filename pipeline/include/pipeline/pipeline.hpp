// `tumbler pipeline CASE`: the DEM run (dem::run_case), then the reduced model's predictions from
// the run's early and late drift windows, then a one-page report (docs/agreement.md). Progress is
// printed to `log` stage by stage (the DEM's own progress line goes to stderr).
#pragma once

#include <iosfwd>
#include <string>

#include "pipeline/agreement_settings.hpp"
#include "pipeline/dem_result.hpp"
#include "pipeline/window_prediction.hpp"

namespace pipeline {

struct PipelineOptions {
  std::string case_path, out_dir = "pipeline", settings_path;
  bool quick = false;     // cap the rotation at the late window's start + 3 s (CI)
  bool force = false, resume = false, progress = true;
};

struct PipelineResult {
  std::string run_file, report, case_used;
  bool quick = false;
  DemResult dem;
  WindowPrediction early, late;
  Comparison early_vs_dem, late_vs_dem;
};

// Quick mode's rotation time: the late window's start plus 3 s.
double quick_duration(double rpm);

PipelineResult run_pipeline(const PipelineOptions& o, std::ostream& log);

}  // namespace pipeline
