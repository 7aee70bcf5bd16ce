// A sweep as a Slurm job array (`tumbler sweep slurm`, docs/sweeps.md): task i runs point i with
// `tumbler sweep task`, stopped a margin below the time limit, and requeues its own array element
// while the point is unfinished (exit status 3), so a point longer than any allocation finishes
// over several. Tested against a real Slurm (tests/slurm/).
#pragma once

#include <string>

#include "sweep/sweep_dir.hpp"

namespace sweep {

struct SlurmOptions {
  std::string partition;            // empty: the cluster's default
  std::string time_limit = "01:00:00";  // [[D-]HH:]MM:SS, as sbatch --time
  int cpus_per_task = 1;            // also run.threads (changes no bit)
  double margin_s = 120;            // the run stops this long before the limit
  int max_requeues = 1000;          // a point that never finishes stops requeueing here
  std::string executable;           // the tumbler binary the tasks run (absolute)
};

// Seconds in an sbatch --time value; throws std::invalid_argument naming it for a bad one.
double slurm_seconds(const std::string& time_limit);
// The job-array script for the sweep in `d` (absolute paths). Throws std::invalid_argument for a
// margin that leaves the run no time.
std::string slurm_script(const SweepDir& d, const SlurmOptions& o);
inline constexpr const char* kSlurmHeader = "#!/bin/bash\n# tumbler sweep slurm";

}  // namespace sweep
