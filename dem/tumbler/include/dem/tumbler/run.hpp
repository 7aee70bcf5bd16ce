// A tumbler run from a case file to its HDF5 file, pictures and summary (`tumbler run`).
//
// Phases: fill (or read a settled bed), settle, rotate for the case's duration. During rotation
// the on-line analysis samples the series every series_interval (I, angle of repose,
// flowing-layer thickness, surface speed, radial segregation, wall co-rotation, largest overlap,
// particles outside, energy budget), writes profiles and snapshots, and checkpoints at a fixed
// wall-clock interval. Checkpoints hold the exact state, so --resume after a kill at any step
// ends bit for bit where an uninterrupted run ends.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/tumbler/case.hpp"

namespace dem {

struct RunOptions {
  std::string case_path;
  std::vector<std::string> overrides;  // `--set section.key=value`, applied to the case file's keys
  std::string output;          // the run's HDF5 file (pictures and checkpoint beside it)
  bool force = false;          // replace an existing output
  bool resume = false;         // continue from <output>.ckpt
  std::string bed_in;          // start from this settled bed instead of filling and settling
  std::string bed_out;         // save the settled bed here
  bool pictures = true;
  bool progress = true;        // progress line on stderr: t, I, particle-steps/s, ETA
  double progress_seconds = 2.0;  // wall time between two progress lines
  // > 0: stop (as if killed, with a checkpoint) once this much wall time has passed since the
  // call, at the next step of the rotation, or while settling at the next 2000-step chunk.
  double stop_after_wall_seconds = 0;
  // false: --stop-after waits for a staged pour to end (a sweep's chunks: the pour is not
  // resumable, so one longer than a chunk would start over at every chunk, for ever).
  bool stop_while_pouring = true;
  bool until_settled = false;  // end the run (complete) as soon as the settled test passes
  // > 0: continue the finished run in `output` this many seconds beyond its end, from the final
  // restart `<output>.restart` it kept; the same bits as a run that long in one go.
  double extend_seconds = 0;
  // Verification only (tests of the monitors): right after the first checkpoint, one particle's
  // velocity is made NaN, or so fast outward (4R per step) that it leaves the tumbler in one
  // step. Never part of a case.
  enum class Sabotage { none, non_finite_velocity, kick_outward };
  Sabotage sabotage = Sabotage::none;
};

// Settled test (docs/tumbler-scene.md): over the last window W (50 s), the run is settled when
// the change of I (mean of the last 5 % of W minus mean of the first 5 %) is below twice the
// fluctuation (standard deviation of I over W) and the means of W's three thirds agree to within
// one fluctuation (so a turning point of I is not taken for a plateau). I_inf is the mean over
// W, its error the standard error of 5 block means. A series shorter than 2 W is never settled
// (long_enough = false); its statistics are those of its last half (window says how long).
struct SettledTest {
  double window = 0, change = 0, fluctuation = 0, thirds_spread = 0, i_inf = 0, i_inf_error = 0;
  bool settled = false, long_enough = false;
};
constexpr double kSettledWindow = 50.0;  // W [s]: runs of 100 s and more can be settled
SettledTest settled_test(const std::vector<double>& t, const std::vector<double>& index,
                         double window_seconds);

// |I| below this is no pattern (docs/tumbler-scene.md); the sign of I decides SLS/LSL.
constexpr double kPatternThreshold = 0.05;
// Radial segregation measure above this: large particles have gathered at the surface.
// core_segregation above this: the small particles have gathered in the core. Chosen on the CI
// scene (tests/scene): a settled, mixed bed reads -0.02, the rotating bed 0.2-0.33 after 2 s.
// (Builds before ea84a55 decided on the biased surface share, threshold 1.3.)
constexpr double kRadialThreshold = 0.1;

struct RunSummary {
  std::size_t small = 0, large = 0, wall = 0;
  std::uint64_t passes = 0;  // flowing-layer passes in the drift table
  std::uint64_t early_passes = 0, late_passes = 0;  // of those, entered in the drift windows
  std::uint64_t trajectories = 0;  // averaged-trajectory starts (all points, both species)
  double simulated = 0, particle_steps_per_second = 0;
  double achieved_fill = 0, angle_of_repose = 0, flowing_layer = 0, surface_speed = 0;
  double corotation = 0, bed_corotation = 0, energy_residual_max = 0, energy_tolerance = 0;
  double max_overlap = 0;  // largest δ/(r_i + r_j) at the samples (series max_overlap)
  bool slipping = false, slumping = false, radially_segregated = false, completed = false;
  SettledTest settled;
  std::vector<std::array<double, 2>> index_so_far;  // (t, I) at up to 8 evenly spaced times
  std::string pattern;  // "SLS", "LSL", "none", or "transient" when not settled
  std::string pictures_error;  // why the pictures were not drawn; empty when they were
};

// Exit statuses of `tumbler run` (and `tumbler sweep task`), for schedulers and scripts: 0 the
// run finished, 2 it failed (an error, named on stderr), kExitStopped it was stopped by
// --stop-after and continues with --resume (or, stopped while pouring, by starting it again).
inline constexpr int kExitStopped = 3;

// Runs the case; returns the summary (completed = false if stopped early by
// stop_after_wall_seconds). Throws CaseError or std::runtime_error with a clear message.
RunSummary run_case(const RunOptions& o, std::ostream& log);

}  // namespace dem
