// The project's one vocabulary of HDF5 datasets: the unit and a one-line description of every
// dataset a DEM run file or a reduced-model prediction holds, attached to each as the attributes
// `units` and `description` (docs/case-files.md, "HDF5 layout"). The two files use the same names
// for the same things (/series/time, /series/segregation_index, /profiles/NNNNNN/{x, c_small,
// c_large}). Units are SI ("1" for a number without one); a name's suffix says its unit where it
// has one (_m, _s, _m2, _J, _m_s, _deg).
#pragma once

#include <hdf5.h>

#include <string>

namespace h5 {

struct DatasetMeaning {
  std::string units, description;  // both empty: not in the vocabulary
};
// `group` is the dataset's group without its number (series, snapshots, profiles, drift,
// drift_early, drift_late, trajectories, trajectory_starts, steady_analytic).
DatasetMeaning dataset_meaning(const std::string& group, const std::string& name);

// Writes the dataset `name` in `group`'s `units` and `description` attributes; a name the
// vocabulary lacks gets none (tests/python/every_dataset_described.py fails on it).
void describe(hid_t group, const std::string& group_name, const std::string& name);

}  // namespace h5
