// `tumbler import-lammps DUMP... --case CASE --out RUN.h5`: the frames of a LAMMPS run of an
// exported deck (lammps_deck.hpp) turned into one of our run files, through the run driver's
// analysis (frame_series.hpp): /series, /profiles, /snapshots, the drift tables /drift,
// /drift_early, /drift_late, the averaged trajectories, the results and the pictures, so that
// `predict --drift`, `combine` and python/tumbler_plot.py take it as one of our runs.
//
// The frames: step 0 is the start of rotation (t = step · Δt, Δt the case's); every step at
// which the run driver samples something (SampleSteps) must have a frame, others are skipped; the
// last frame is the final state (sampled, profiled and kept as a snapshot, as a run's end). A
// frame that repeats the previous one's step (a continued LAMMPS run's first) is skipped. Types
// are mapped to species by their diameters, which must lie in the case's ranges.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/tumbler/run.hpp"

namespace dem {

struct ImportLammpsOptions {
  std::vector<std::string> dumps;  // in the order they were written
  std::string case_path;           // the case the deck was exported from
  std::string output;              // the run file
  bool force = false;              // replace an earlier run file (only one this program wrote)
  bool pictures = true;
  bool progress = true;            // a line on stderr every few seconds
};

struct ImportLammpsResult {
  RunSummary summary;
  std::size_t frames = 0, used = 0, skipped = 0, repeated = 0;
  double dump_interval = 0;  // [s], between the first two frames
};

ImportLammpsResult import_lammps(const ImportLammpsOptions& o, std::ostream& log);

}  // namespace dem
