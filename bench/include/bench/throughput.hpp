// Throughput benchmarks of the DEM on named scenes (`tumbler bench`, docs/performance.md).
//
// Scenes:
//   scaled-smooth  the shared scaled tumbler of bench/data/lammps (R = 3.5 cm, 2 + 4 mm ±5 %, 30 %
//                  fill, 15 rpm, Δt_c = 1e-4 s, e = 0.87, μ = 0.7, Δt = 2 µs, smooth wall) from
//                  the settled LAMMPS bed settled_R0.035.data: the same start as the LAMMPS decks.
//   scaled-rough   the same bed inside a rough wall of fixed 2 mm particles (inner envelope R).
//   paper-smooth   R = 7 cm (~35,000 particles), filled loose and settled by dem::settle.
//   loose          a loose bed of radius --radius, not settled: cost against N.
// Every scene starts rotating, runs a warm-up, then `steps` steps `repeat` times; the median of
// the repeats is the result. Speed is measured here, never asserted in a test.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <array>
#include <string>
#include <vector>

#include "dem/engine/particles.hpp"

namespace dem {

struct BenchOptions {
  std::string scene = "scaled-smooth";
  std::uint64_t steps = 10000;
  // Steps after the start of rotation before measuring; < 0: the scene's default (2000; the
  // rough wall 25000 = 0.05 s, for the bed to settle into the wall's hollows; loose 5000).
  long long warmup = -1;
  int threads = 1;
  int repeat = 3;
  std::string bed_data;          // LAMMPS data file; empty: bench/data/lammps/tumbler/...
  std::string repo_root = ".";   // where the default bed_data is looked up from
  bool settle_soft = false;      // paper-smooth: 0.05 s of settling instead of the case's 0.5 s
  bool energy = true;            // energy tracking, as `tumbler run` does
  std::uint64_t analysis_every = 5000;  // steps between on-line analysis samples (0: none)
  double radius = 0.035;         // loose scene only
  double skin = 0.0;             // neighbour skin [m]; 0: the case default 0.1 d_small = 0.2 mm
  double near_share = 0.0;       // near lists' skin as a share of the skin; 0: the default
  double settle = 0.0;           // loose scene: settle by dem::settle for this long first [s]
  std::string bed_in;            // loose scene: start from this bed (write_bed text), no settle
  std::string bed_out;           // loose scene: write the bed here after the settle
  double collision_time = 0.0;   // Δt_c [s]; 0: the shared scene's 1e-4 s
  double dt_ratio = 0.0;         // Δt_c / Δt; 0: the shared scene's 50
  long long resort_every = -1;   // steps between spatial re-sorts; < 0: the scenes' default
  long long prefetch_from = -1;  // particles from which the pair loop prefetches; < 0: the default
  bool shuffle = false;          // shuffle the free particles' memory order at the start of
                                 // rotation (the order a long run decays to)
  bool order_study = false;      // after the warm-up: cost as built, shuffled, re-sorted (log)
  bool thread_study = false;     // after the warm-up: 1 against `threads` threads, interleaved (log)
};

struct BenchRepeat {
  double seconds = 0, particle_steps_per_second = 0;
  double forces = 0, walls = 0, rebuild = 0, integrate = 0, wait = 0, analysis = 0;  // seconds (thread 0's)
  std::array<double, 2> lanes{};  // seconds in each force lane
  std::uint64_t rebuilds = 0, near_builds = 0;
};

struct BenchResult {
  BenchOptions options;
  std::string description;               // what the scene was set up from, and how
  std::size_t particles = 0;             // free particles (what particle-steps count)
  std::size_t fixed = 0, active_fixed = 0;
  std::size_t contacts = 0, neighbour_pairs = 0;
  std::array<std::size_t, 2> lane_pairs{}, lane_near{}, lane_contacts{};  // the force lanes' shares, at the end
  std::array<std::size_t, 2> lane_lo{}, lane_hi{};           // the slots each lane's contacts touch
  double max_overlap = 0;
  std::vector<BenchRepeat> repeats;
  BenchRepeat median;                    // median throughput; the split of that repeat
  double ns_per_particle_step_per_thread = 0;
  double rss_bytes_per_particle = 0;     // resident-set growth from before the scene to after warm-up
  double array_bytes_per_particle = 0;   // particle arrays + neighbour list + histories (counted)
  double setup_seconds = 0;
};

inline constexpr long long kMaxBenchSteps = 1000000000;  // --steps, --warmup, --resort, --analysis-every
// Throws std::invalid_argument naming the first option out of range, its value and the range
// (bench/src/bench_options.cpp). run_bench calls it first.
void check_bench_options(const BenchOptions& o);
BenchResult run_bench(const BenchOptions& o, std::ostream& log);
void print_bench(std::ostream& out, const BenchResult& r);
void print_bench_json(std::ostream& out, const BenchResult& r);

}  // namespace dem
