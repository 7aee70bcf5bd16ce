// A sweep's folder (docs/sweeps.md): the sweep file it came from (sweep.toml), one resolved case
// per point (cases/<name>.toml), the manifest (manifest.csv) and each point's run: <name>.h5 (or
// .h5.partial with its checkpoints while it is under way), <name>.log and, if it failed,
// <name>.failed. The state of a point is read from those files, so any runner, local or Slurm,
// and any number of restarts agree on it.
#pragma once

#include <string>
#include <vector>

#include "sweep/sweep_file.hpp"

namespace sweep {

enum class PointState { pending, resumable, finished, failed };
std::string to_string(PointState s);

struct SweepDir {
  std::string dir;
  SweepSpec spec;
  std::vector<Point> points;
  std::string case_path(const Point& p) const;
  std::string run_path(const Point& p) const;  // <dir>/<name>.h5
  PointState state(const Point& p) const;
};

// Writes the folder for a sweep file: a copy of the sweep file and its base case, the points'
// cases and the manifest. A folder that holds another sweep's manifest is refused without force;
// runs already in it are kept (they continue if their case is the point's, and are refused by
// --resume otherwise).
SweepDir expand_into(const std::string& sweep_file, const std::string& dir, bool force);
// Reads a folder written by expand_into (from its copy of the sweep file).
SweepDir open_sweep_dir(const std::string& dir);
// Rewrites the manifest with the states as they are now.
void write_manifest(const SweepDir& d);

inline constexpr const char* kManifestHeader = "point,name";

}  // namespace sweep
