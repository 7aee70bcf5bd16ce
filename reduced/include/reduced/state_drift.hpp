// Drift by state (docs/reduced-model.md §13): the DEM's /drift_state table holds the per-pass
// statistics binned by the entry x *and* by the large share c of the axial profile at that x
// (dem/analysis/drift.hpp). It gives a transport whose drift depends on the local composition,
// v(x, c), while the diffusivities stay functions of x alone: over the passes of a run the spread
// per pass changed by tens of per cent between mixed and segregated beds, the drift by its sign.
#pragma once

#include <string>
#include <vector>

#include "reduced/drift_table.hpp"
#include "reduced/transport.hpp"

namespace reduced {

struct StateDriftTable {
  std::vector<double> states;   // the composition bins' centres c_b, increasing
  std::vector<DriftTable> bins;  // the rows of each bin, x increasing (a bin may have one row)
  std::string origin;
};

// CSV: the x-only table's header after a first column c_large (what `tumbler run` writes as
// <run>_drift_state.csv); HDF5: group /drift_state, the same names as datasets. Rows of one bin
// come together, x increasing within it. Errors name the file, line, column and range.
StateDriftTable read_state_drift_csv(const std::string& path);
StateDriftTable parse_state_drift_csv(const std::string& csv_text, const std::string& origin);
StateDriftTable read_state_drift_hdf5(const std::string& path, const std::string& group = "drift_state");
// Dispatches on the extension as read_drift_table does.
StateDriftTable read_state_drift_table(const std::string& path, const std::string& group = "drift_state");
// check_fits (reduced/drift_table.hpp) on every bin: a bin's drift beyond the tumbler must not
// average out in the pool.
void check_fits(const StateDriftTable& table, const Bed& bed);
// True when `path` holds a table by state: an HDF5 group with c_large, or a CSV header starting so.
bool is_state_drift_table(const std::string& path, const std::string& group);

// The x-only table of the same passes: at every x any bin has, the bins' counts, means, variances
// (pooled exactly from the per-bin sample variances) and periods combined. Needs counts.
DriftTable pooled(const StateDriftTable& table);

struct StateModelSettings {
  // A bin's row is taken as measured only with at least this many passes of each species: its
  // drift difference then has a sampling error below ~30 % of the spread per pass over √n.
  double min_passes = 30;
};

// The transport of a table by state. Diffusivities and the reference drift v(x) from pooled(),
// exactly as transport_from_passes(interpolated_passes(pooled(table))). Per composition bin b the
// drift v_b(x) = v(x) + Δ_b(x), Δ_b a spline (as in interpolated_passes) through the departures
// μ_L/T_L − μ_S/T_S − v at the pooled rows: measured where the bin has min_passes of each species,
// else that of the nearest measured bin in c at that x (the mean of two equally near), else 0.
// Bins measured nowhere are left out. Refused: half tables (x >= 0 only), no bin measured.
Transport transport_from_state_table(const StateDriftTable& table, const StateModelSettings& settings = {});

// The same departures Δ_b(x), measured on `source`, added to another transport's drift: a scene
// whose short run gave only an x-only table borrows the composition dependence of a scene that was
// run through its segregation (docs/agreement.md, "Drift by state"). `base` keeps its diffusivities.
// transport_from_state_table(t) is with_state_departures(x-only transport of pooled(t), t).
Transport with_state_departures(const Transport& base, const StateDriftTable& source,
                                const StateModelSettings& settings = {});

// How many rows of each bin counted as measured (for reports), in the order of `states`.
std::vector<int> measured_rows(const StateDriftTable& table, const StateModelSettings& settings = {});

}  // namespace reduced
