// The checkpoints of a tumbler run (run.cpp): the run's own state beside the simulation's, the
// rotation's checkpoint (state, pass tracker, trajectory averager, simulation) and the settling
// checkpoint. Both are written in the engine's checkpoint envelope (checkpoint_file.hpp) under
// a temporary name and renamed into place; both are read back only for the run they belong to.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include "dem/analysis/drift.hpp"
#include "dem/analysis/trajectories.hpp"
#include "dem/engine/checkpoint_file.hpp"
#include "dem/engine/simulation.hpp"
#include "dem/io/run_file.hpp"
#include "dem/tumbler/case.hpp"
#include "dem/tumbler/scene.hpp"

namespace dem {

// The run's own state beside the simulation's: everything a resumed run needs.
struct RunState {
  Columns series;
  std::uint64_t rotation_step0 = 0;  // sim.steps() when rotation started
  double energy0 = 0;                // E_mech at rotation start
  EnergyLedger ledger0;
  double achieved_fill = 0;
};

void save_state(std::ostream& o, const RunState& s);
RunState load_state(std::istream& in);

// Whose checkpoints a run writes and accepts: its case (without the keys that change only the
// cost, skin and threads, which a resume may change), its seed, and its run file's run_id
// (empty for a run file from before run ids).
CheckpointIdentity checkpoint_identity(const Case& c, const std::string& run_id);
// A new run file's run_id: 128 random bits, in hex.
std::string new_run_id();

// The checkpoint of a run still settling: where the settle is, and the simulation.
void write_settle_checkpoint(const std::string& path, const CheckpointIdentity& id, const Simulation& sim,
                             const SettlePoint& at);
// Throws CheckpointError (and changes nothing on disk) for a checkpoint that is not this run's.
// `legacy` says whether it was written before the envelope (format 1).
SettlePoint read_settle_checkpoint(const std::string& path, const CheckpointIdentity& id, Simulation& sim,
                                   bool& legacy);

// The rotation's checkpoint beside the output; the one it replaces is kept as `path`.prev.
void write_checkpoint(const std::string& path, const CheckpointIdentity& id, const Simulation& sim,
                      const RunState& st, const PassTracker& tracker, const TrajectoryAverager& traj);
// Reads all four parts and checks that they agree (particle counts, series lengths); returns
// whether it was written before the envelope.
bool read_checkpoint(const std::string& path, const CheckpointIdentity& id, Simulation& sim, RunState& st,
                     PassTracker& tracker, TrajectoryAverager& traj);

}  // namespace dem
