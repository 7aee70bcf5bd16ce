// The run file's vocabulary: the unit and a one-line description of every dataset a run writes,
// attached to each as the attributes `units` and `description` (docs/case-files.md, "Run file").
// Units are SI ("1" for a number without one); a name's suffix says its unit where it has one
// (_m, _s, _m2, _J, _m_s, _deg).
#pragma once

#include <string>

namespace dem {

struct DatasetMeaning {
  std::string units, description;  // both empty: not in the vocabulary
};
// `group` is the dataset's group without its number (series, snapshots, profiles, drift,
// drift_early, drift_late, trajectories, trajectory_starts).
DatasetMeaning dataset_meaning(const std::string& group, const std::string& name);

}  // namespace dem
