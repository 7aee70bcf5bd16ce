// Per-pass drift tables (docs/reduced-model.md §4): per species, the mean and variance of the axial
// displacement over one pass (flowing layer + fixed bed) against the entry position x, and the
// pass period. Read from CSV or from the HDF5 group /drift the DEM writes; interpolated with GSL.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "reduced/geometry.hpp"
#include "reduced/transport.hpp"

namespace reduced {

struct DriftTable {
  std::vector<double> x_m;
  std::vector<double> mean_dx_small_m, mean_dx_large_m;
  std::vector<double> var_dx_small_m2, var_dx_large_m2;
  std::vector<double> pass_period_small_s, pass_period_large_s;  // both = pass_period_s if absent
  std::vector<double> n_small, n_large;                          // empty when absent
  std::string origin;                                            // file name, for messages
  std::vector<int> lines;  // CSV: the file line of each row, for messages (empty otherwise)
};

// Column names shared by the CSV header and the HDF5 datasets.
inline constexpr const char* kRequiredColumns[] = {"x_m",
                                                   "mean_dx_small_m",
                                                   "mean_dx_large_m",
                                                   "var_dx_small_m2",
                                                   "var_dx_large_m2",
                                                   "pass_period_s"};
inline constexpr const char* kOptionalColumns[] = {"pass_period_small_s", "pass_period_large_s",
                                                   "n_small", "n_large"};

// Checks sizes (>= 2 rows), x increasing by >= 1 nm per row (a half table starting at 0 or
// >= 0.5 nm), variances >= 0, periods in (0, 1e6] s, counts whole and >= 0; errors name the
// file (and line, for CSV), the column, the row and the allowed range.
void validate(const DriftTable& table);
// The checks on each row alone (values and ranges), without those on the table's shape (row count,
// increasing x): for the rows of one composition bin of a table by state (reduced/state_drift.hpp).
void validate_rows(const DriftTable& table);

// CSV fields must be plain decimal numbers (digits, an optional '.', an optional exponent):
// hexadecimal, inf, nan and anything else strtod would take are refused, naming line and column.
DriftTable read_drift_csv(const std::string& path);
// The same from the text of a CSV table; `origin` names it in messages.
DriftTable parse_drift_csv(const std::string& csv_text, const std::string& origin);
// The same, with the rows checked one by one only (validate_rows).
DriftTable parse_drift_rows(const std::string& csv_text, const std::string& origin);
// A CSV file's text, refused beyond 8 MiB (no drift table is that long).
std::string read_table_text(const std::string& path);
// HDF5: 1-D double datasets in one group, /drift by default; the DEM's run file also holds the
// drift windows /drift_early and /drift_late (docs/tumbler-scene.md). `group` is one plain name.
DriftTable read_drift_hdf5(const std::string& path, const std::string& group = "drift");
// Whether a path names an HDF5 file (.h5 or .hdf5): the readers' dispatch.
bool is_hdf5_path(const std::string& path);
// Refuses a group that is not one plain name (empty, or with a '/').
void check_drift_group_name(const std::string& group);
// Dispatches on the extension (.h5/.hdf5 → HDF5 group `group`, anything else → CSV).
DriftTable read_drift_table(const std::string& path, const std::string& group = "drift");

void write_drift_csv(const DriftTable& table, const std::string& path);
void write_drift_hdf5(const DriftTable& table, const std::string& path,
                      const std::string& group = "drift");

// Refuses what this tumbler cannot produce: entry positions outside the sphere (|x_m| > R:
// millimetres by mistake?), a per-pass mean drift beyond its diameter (|mean_dx| > 2R) or a
// spread beyond it (var_dx > (2R)²). Both readers' tables go through it (`tumbler predict`).
void check_fits(const DriftTable& table, const Bed& bed);

// Interpolated pass statistics: GSL Steffen splines (monotone between nodes, so a variance never
// dips below its neighbouring samples; linear with two rows). A table with x >= 0 only is taken as
// one half of a mirror-symmetric bed (means odd, the rest even). Beyond the first and last rows the
// end values are held. Thread-safe: no GSL accelerator is shared.
DriftSource interpolated_passes(const DriftTable& table);

}  // namespace reduced
