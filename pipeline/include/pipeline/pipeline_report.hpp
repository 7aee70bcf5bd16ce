// The pipeline's one-page report: DIR/report.md with DIR/drift.png (measured per-pass drift per
// species, both windows), DIR/index.png (the DEM's I(t) and both predictions on the same axes),
// DIR/<window>_profiles.png and _index.png (each prediction) and the run's trajectory views.
#pragma once

#include <string>

#include "pipeline/agreement_settings.hpp"

namespace pipeline {

struct PipelineResult;

// Which window predicts the DEM's pattern, in one sentence ("DEM not settled" when it is not).
std::string window_verdict(const PipelineResult& r);

// Writes the report and its pictures; returns the report's path.
std::string write_pipeline_report(const std::string& dir, const PipelineResult& r,
                                  const AgreementSettings& s);

}  // namespace pipeline
