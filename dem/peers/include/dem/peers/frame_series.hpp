// The run driver's sampling schedule and its analysis of one state (dem/tumbler/src/run.cpp:
// CaseRun::rotate, sample), for states that come from elsewhere: the frames
// of a LAMMPS run (import_lammps.hpp). The same dem/analysis functions with the same settings, so
// that a run file from either code means the same thing. What needs our engine's contact state is
// not measured: the wall's work and the dissipation (NaN, as with output.energy_budget = false);
// mechanical_energy_change_J is kinetic + potential (no stored spring energy).
// The results of the finished series are dem/tumbler/run_results.hpp's, as for our runs.
#pragma once

#include <cstdint>

#include "dem/analysis/drift.hpp"
#include "dem/engine/particles.hpp"
#include "dem/io/run_file.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/tumbler/run.hpp"
#include "dem/tumbler/run_results.hpp"

namespace dem {

// Steps between the run's samples, counted from the start of rotation (as CaseRun::every).
struct SampleSteps {
  std::uint64_t series = 1, drift = 1, profile = 1, snapshot = 1;
  bool due(std::uint64_t k) const { return k % series == 0 || k % drift == 0 || k % profile == 0 || k % snapshot == 0; }
  std::uint64_t next_due(std::uint64_t k) const;  // the first step after k at which something is due
  std::uint64_t stride() const;                   // their greatest common divisor: a dump interval that has them all
};
// The drift tracker and the trajectories observe every 5 ms (run.cpp's k_drift).
inline constexpr double kDriftObservationSeconds = 0.005;
SampleSteps sample_steps(const Case& c);

double kinetic_plus_potential(const Particles& p);  // free particles, gravity 9.81 m/s² along −z
// Largest δ/(r_i + r_j) over the free particles' pairs and, for a smooth wall, δ/(2 r_i) of their
// contacts with it (the engine's measure, Simulation::max_overlap).
double largest_overlap(const Particles& p, const Case& c);

// One sample of /series at rotation time t (CaseRun::sample).
void sample_series(Columns& series, double t, const Particles& p, const Case& c, double energy0);

}  // namespace dem
