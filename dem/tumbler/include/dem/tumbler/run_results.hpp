// What a run's series and drift tables mean as results, worked out once for every run file:
// `tumbler run` (run.cpp) and `tumbler import-lammps` (dem/peers/import_lammps) both finish
// through these, so a run file from either code means the same thing.
#pragma once

#include "dem/analysis/drift.hpp"
#include "dem/io/run_file.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/tumbler/run.hpp"

namespace dem {

// The results worked out from the series, into s: the flow statistics after the first quarter
// turn (the start-up of the flow), slip and slumping, the largest overlap and energy residual
// (NaN without a finite residual or with output.energy_budget = false), radial segregation, the
// settled test, I at up to 8 times, the pattern.
void summarise_series(RunSummary& s, const Columns& series, const Case& c);
// Those results as the run file's root attributes.
Attributes result_attributes(const RunSummary& s);
// A drift table as run-file columns (/drift, /drift_early, /drift_late).
Columns drift_columns(const DriftColumns& d);
// The drift by state into the run file (/drift_state, always there, with `passes`; empty and
// marked "not recorded" when the tracker resumed from a checkpoint that predates it) and, when it
// has rows, as <base>_drift_state.csv (docs/tumbler-scene.md, "Drift by state").
void write_state_drift(RunFile& file, const PassTracker& tracker, const std::string& base);

}  // namespace dem
