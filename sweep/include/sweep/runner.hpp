// Running a sweep's points: one chunk of one point in this process (`tumbler sweep task`, what a
// Slurm array task runs), or all points on this machine, round robin in chunks of wall time at
// the lowest priority (`tumbler sweep run`). A point is started, resumed from its checkpoint, or
// skipped when finished or failed, from its files alone (SweepDir::state).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "sweep/sweep_dir.hpp"

namespace sweep {

struct TaskOptions {
  double stop_after_s = 0;  // > 0: stop (resumable) after this much wall time
  int threads = 0;          // > 0: run.threads for this chunk (changes no bit)
};
// Exit status as `tumbler run`'s: 0 the point is finished (now or before), dem::kExitStopped it
// was stopped and continues at its next chunk, 2 it failed: the error is in <name>.failed and
// <name>.log, and the point is skipped until <name>.failed is removed.
int run_task(const SweepDir& d, std::size_t point, const TaskOptions& o);

struct LocalOptions {
  int jobs = 1;             // points run at a time (each one thread)
  double chunk_s = 1200;    // wall seconds of one point before the next gets its turn
  std::string executable;   // this program, run as `EXECUTABLE sweep task DIR POINT --stop-after CHUNK`
  std::string only;         // non-empty: only the points whose names match this glob
};
// Returns the number of points that failed.
int run_local(const SweepDir& d, const LocalOptions& o, std::ostream& log);

}  // namespace sweep
