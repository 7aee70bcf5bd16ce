// `tumbler compare-lammps`: the physics of our DEM beside LAMMPS's on the shared benchmark scene
// (scaled-smooth, bench/data/lammps), over the same simulated time from the same settled bed.
// Ours is run here (or read back from a dump it wrote); LAMMPS's state comes from a text dump
// written at the same times (scripts/lammps/physics.in). Both go through observe_tumbler
// (dem/analysis/observables.hpp): one analysis for both codes.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/analysis/observables.hpp"

namespace dem {

struct CompareLammpsOptions {
  std::string lammps_dump;        // LAMMPS dump with frames every --every from t = 0 (required)
  std::string ours_dump;          // read our series from this dump instead of running (optional)
  std::string write_dump;         // write our samples to this dump as we run (optional)
  std::string bed_data;           // the settled bed; empty: default_bed_data(repo_root)
  std::string repo_root = ".";
  double duration = 1.0;          // simulated time [s], (0, 1000]
  double every = 0.01;            // sampling interval [s], a whole number of steps, divides duration
  double print_every = 0.05;      // rows of the printed time series [s], a multiple of every
  double window_start = 0.2;      // time means over [window_start, window_end) [s]
  double window_end = -1;         // < 0: the duration
  int blocks = 5;                 // blocks for the standard errors, [2, 1000]
  int threads = 1;                // [1, 256]; trajectories do not depend on it
  long long lammps_step0 = -1;    // LAMMPS step of t = 0; < 0: the first frame's step
};

// Throws std::invalid_argument naming the option, its value and the allowed range.
void validate(const CompareLammpsOptions& o, double dt);

struct ObservableSeries {
  std::string description;
  std::vector<double> t;
  std::vector<TumblerObservables> obs;
  std::vector<std::size_t> atoms;
};

// The observables of one code on the sampling grid t_k = k·every, k = 0 … duration/every.
ObservableSeries run_ours(const CompareLammpsOptions& o, std::ostream& log);
// From a dump (LAMMPS's, or ours from --write-dump): the frames on the grid, t = (step − step0)·dt.
// Frames off the grid or beyond the duration are skipped (and counted); a missing grid point is
// an error naming the time and step.
ObservableSeries read_series(const std::string& dump, long long step0, double dt, const CompareLammpsOptions& o,
                             std::ostream& log);

struct ObservableComparison {
  std::string key, unit;
  BlockMean ours, lammps;
  double difference = NAN;          // ours − LAMMPS
  double difference_in_se = NAN;    // over the combined SE
};
struct CompareLammpsResult {
  CompareLammpsOptions options;
  double dt = 0;
  ObservableSeries ours, lammps;
  std::vector<ObservableComparison> rows;
};

CompareLammpsResult compare_lammps(const CompareLammpsOptions& o, std::ostream& log);
// The comparison of two series already in hand (for tests and re-analysis).
std::vector<ObservableComparison> compare_series(const ObservableSeries& ours, const ObservableSeries& lammps,
                                                 const CompareLammpsOptions& o);

void print_compare_lammps(std::ostream& out, const CompareLammpsResult& r);
void print_compare_lammps_json(std::ostream& out, const CompareLammpsResult& r);

}  // namespace dem
