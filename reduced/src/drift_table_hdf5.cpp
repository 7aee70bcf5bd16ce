// The HDF5 form of a drift table: group /drift holding 1-D double datasets named like the CSV
// columns (docs/reduced-model.md §4). This is the layout the DEM's run.h5 uses.
#include <cstdio>
#include <stdexcept>

#include "h5/h5.hpp"
#include "reduced/drift_table.hpp"

namespace reduced {

namespace {
// One 1-D column of the table; a missing or multi-dimensional one is refused naming the file.
std::vector<double> column(const h5::Handle& group, const std::string& name, const std::string& where) {
  if (!h5::exists(group.get(), name)) throw std::invalid_argument(where + ": dataset " + name + " is missing");
  try {
    return h5::read_doubles(group.get(), name);
  } catch (const h5::Error& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

}  // namespace

void check_drift_group_name(const std::string& g) {
  if (g.empty() || g.find('/') != std::string::npos)
    throw std::invalid_argument("drift group = '" + g +
                                "' is not allowed: one plain HDF5 group name such as drift, "
                                "drift_early or drift_late");
}

DriftTable read_drift_hdf5(const std::string& path, const std::string& name) {
  check_drift_group_name(name);
  const h5::Handle file = h5::open_file(path, false);
  if (!h5::exists(file.get(), name))
    throw std::invalid_argument(path + ": group /" + name + " is missing");
  const h5::Handle group = h5::open_group(file.get(), name);
  const std::string where = path + ":/" + name;
  DriftTable t;
  t.origin = where;
  t.x_m = column(group, "x_m", where);
  if (t.x_m.empty())  // a run file writes every drift group, empty when no bin qualified
    throw std::invalid_argument(where + " is empty: no bin had enough passes of both species (its attribute "
                                "`passes` counts the passes it saw)");
  t.mean_dx_small_m = column(group, "mean_dx_small_m", where);
  t.mean_dx_large_m = column(group, "mean_dx_large_m", where);
  t.var_dx_small_m2 = column(group, "var_dx_small_m2", where);
  t.var_dx_large_m2 = column(group, "var_dx_large_m2", where);
  const auto common = column(group, "pass_period_s", where);
  t.pass_period_small_s = h5::exists(group.get(), "pass_period_small_s")
                              ? column(group, "pass_period_small_s", where)
                              : common;
  t.pass_period_large_s = h5::exists(group.get(), "pass_period_large_s")
                              ? column(group, "pass_period_large_s", where)
                              : common;
  if (h5::exists(group.get(), "n_small")) t.n_small = column(group, "n_small", where);
  if (h5::exists(group.get(), "n_large")) t.n_large = column(group, "n_large", where);
  validate(t);
  return t;
}

void write_drift_hdf5(const DriftTable& t, const std::string& path, const std::string& name) {
  check_drift_group_name(name);
  validate(t);
  const std::string tmp = path + ".partial";
  {
    const h5::Handle file = h5::create_file(tmp);
    const h5::Handle group = h5::create_group(file.get(), name.c_str());
    h5::write_fixed(group.get(), "x_m", t.x_m);
    h5::write_fixed(group.get(), "mean_dx_small_m", t.mean_dx_small_m);
    h5::write_fixed(group.get(), "mean_dx_large_m", t.mean_dx_large_m);
    h5::write_fixed(group.get(), "var_dx_small_m2", t.var_dx_small_m2);
    h5::write_fixed(group.get(), "var_dx_large_m2", t.var_dx_large_m2);
    std::vector<double> common(t.x_m.size());
    for (size_t i = 0; i < common.size(); ++i)
      common[i] = 0.5 * (t.pass_period_small_s[i] + t.pass_period_large_s[i]);
    h5::write_fixed(group.get(), "pass_period_s", common);
    h5::write_fixed(group.get(), "pass_period_small_s", t.pass_period_small_s);
    h5::write_fixed(group.get(), "pass_period_large_s", t.pass_period_large_s);
    if (!t.n_small.empty()) h5::write_fixed(group.get(), "n_small", t.n_small);
    if (!t.n_large.empty()) h5::write_fixed(group.get(), "n_large", t.n_large);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

}  // namespace reduced
