// What a run's series and drift tables mean as results, worked out once for every run file:
// `tumbler run` (run.cpp) and `tumbler import-lammps` (dem/peers/import_lammps) both finish
// through these, so a run file from either code means the same thing.
#pragma once

#include <string>
#include <vector>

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
// <base>_drift_state.csv alone, when the tracker recorded the table and it has rows (a run's chunk
// stops write it so that the table so far can be used before the run ends).
void write_state_drift_csv(const PassTracker& tracker, const std::string& base);

// A run file's path without its extension (out/a.h5 → out/a): the stem of what is written beside it.
std::string run_base(const std::string& h5);
// What a run writes beside its run file: pictures and drift tables (the whole run's, each
// window's, by state). `tumbler run` and `tumbler import-lammps` claim exactly these, so an earlier
// run's are never overwritten without --force, and --force removes them, so that none can pass for
// the new run's.
std::vector<std::string> side_outputs(const std::string& h5, double rpm);

}  // namespace dem
