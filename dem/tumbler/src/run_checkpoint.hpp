// The checkpoints of a tumbler run (run.cpp): the run's own state beside the simulation's, the
// rotation's checkpoint (state, pass tracker, trajectory averager, simulation) and the settling
// checkpoint. Both are written under a temporary name and renamed into place.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include "dem/analysis/drift.hpp"
#include "dem/analysis/trajectories.hpp"
#include "dem/engine/simulation.hpp"
#include "dem/io/run_file.hpp"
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

// The checkpoint of a run still settling: where the settle is, and the simulation.
void write_settle_checkpoint(const std::string& path, const Simulation& sim, const SettlePoint& at);
SettlePoint read_settle_checkpoint(const std::string& path, Simulation& sim);

// The rotation's checkpoint beside the output.
void write_checkpoint(const std::string& path, const Simulation& sim, const RunState& st,
                      const PassTracker& tracker, const TrajectoryAverager& traj);

}  // namespace dem
